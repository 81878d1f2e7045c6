//! The glass-box views as HTML text: the method step by step, the energy of a mode, and a
//! periodic load's response, from the tables and sentences of [`super::method`],
//! [`super::glass`] and [`super::periodic`].
//!
//! The page shows this text in one raw-HTML node and listens to it by delegation (a spring's
//! button carries `data-spring`, a window's buttons `data-move`, a cell `data-i` and `data-j`).
//! Built as text, the views cost the page a fraction of the code that the same elements cost
//! as Yew nodes (every element of `html!` is code in the wasm), and they are tested natively.
//! Everything that comes from the model (ids, names) is escaped.

use std::fmt::Write;
use std::ops::Range;

use super::format::{Emphasis, sig, with_unit};
use super::glass::{
    TABLE_LIMIT, coupling_notes, kinetic_table, sizing_table, spring_block, start_for,
    strain_table, window,
};
use super::method::{MethodSteps, Table};
use super::periodic::OutputPeriod;
use crate::model::{Model, Probe};
use crate::solver::{Energy, Modes, PeriodicResponse, Uncoupled};

/// Appends `text` with `&`, `<`, `>`, `"` and `'` escaped: safe as element content and as a
/// quoted attribute value.
pub fn escape(out: &mut String, text: &str) {
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
}

/// `<tag class="class">text</tag>`, the text escaped.
fn element(out: &mut String, tag: &str, class: &str, text: &str) {
    let _ = write!(out, "<{tag} class=\"{class}\">");
    escape(out, text);
    let _ = write!(out, "</{tag}>");
}

/// A step's opening: its section, heading and line of explanation.
fn step(out: &mut String, title: &str, line: &str) {
    out.push_str("<section class=\"step\">");
    element(out, "h3", "", title);
    element(out, "p", "small", line);
}

/// How a table is marked.
#[derive(Clone, Debug, Default)]
pub struct Marks<'a> {
    /// Rows to highlight (a spring's rows of A).
    pub rows: Option<Range<usize>>,
    /// Cells to highlight (the entries of K a spring makes up).
    pub cells: &'a [(usize, usize)],
    /// Nonzero cells take keyboard focus (the entries of K, whose springs the page names).
    pub focusable: bool,
    /// A column of percentages drawn as bars behind the numbers.
    pub bars: Option<usize>,
    /// Rows and columns to bring into the window when they change (a chosen spring's).
    pub focus: (&'a [usize], &'a [usize]),
}

#[derive(Clone, Debug, PartialEq)]
struct Window {
    id: String,
    start: (usize, usize),
    focus: (Vec<usize>, Vec<usize>),
}

/// Where each table's window starts, kept by the page between renders: a table stays where
/// the student moved it, and moves to a newly chosen spring's rows and DOFs.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Windows(Vec<Window>);

impl Windows {
    fn entry(&mut self, id: &str) -> &mut Window {
        let k = match self.0.iter().position(|w| w.id == id) {
            Some(k) => k,
            None => {
                self.0.push(Window {
                    id: id.to_owned(),
                    start: (0, 0),
                    focus: Default::default(),
                });
                self.0.len() - 1
            }
        };
        &mut self.0[k]
    }

    /// The rows and columns table `id` (n × m) shows now: all of them when it has at most
    /// [`TABLE_LIMIT`] rows or columns (a list, which scrolls), else a window of the limit.
    pub fn shown(
        &mut self,
        id: &str,
        (n, m): (usize, usize),
        focus: (&[usize], &[usize]),
    ) -> (Range<usize>, Range<usize>) {
        if n <= TABLE_LIMIT || m <= TABLE_LIMIT {
            return (0..n, 0..m);
        }
        let w = self.entry(id);
        if (w.focus.0.as_slice(), w.focus.1.as_slice()) != focus {
            w.focus = (focus.0.to_vec(), focus.1.to_vec());
            w.start = (
                start_for(focus.0, w.start.0, n, TABLE_LIMIT),
                start_for(focus.1, w.start.1, m, TABLE_LIMIT),
            );
        }
        let rows = window(n, w.start.0, TABLE_LIMIT);
        let cols = window(m, w.start.1, TABLE_LIMIT);
        w.start = (rows.start, cols.start);
        (rows, cols)
    }

    /// Moves table `id`'s window by half a window of rows or columns (`by` = ±1), as its
    /// buttons' `data-move="id rows -1"` say; the next [`Windows::shown`] keeps it inside.
    pub fn shift(&mut self, how: &str) {
        let mut words = how.split(' ');
        let (Some(id), Some(what), Some(by)) = (words.next(), words.next(), words.next()) else {
            return;
        };
        let by: isize = by.parse().unwrap_or(0) * (TABLE_LIMIT / 2) as isize;
        let w = self.entry(id);
        let slot = if what == "rows" {
            &mut w.start.0
        } else {
            &mut w.start.1
        };
        *slot = (*slot as isize + by).max(0) as usize;
    }
}

/// The window's note and buttons for one direction, when the table does not fit.
fn window_part(out: &mut String, id: &str, what: &str, shown: &Range<usize>, all: usize) {
    if shown.len() == all {
        return;
    }
    let _ = write!(
        out,
        "<span class=\"window-part\">{what} {}–{} of {all}",
        shown.start + 1,
        shown.end
    );
    for (by, mark, off) in [(-1, '‹', shown.start == 0), (1, '›', shown.end == all)] {
        let _ = write!(
            out,
            "<button type=\"button\" class=\"icon-button\" data-move=\"{id} {what} {by}\" aria-label=\"{} {what}\"{}>{mark}</button>",
            if by < 0 { "earlier" } else { "later" },
            if off { " disabled" } else { "" }
        );
    }
    out.push_str("</span>");
}

/// A table of numbers: its title as caption, its row and column names, each cell in
/// engineering notation (blank for an exact zero, greyed when small) with its indices and
/// full value (`data-i`, `data-j`, `data-value`); when it has more than [`TABLE_LIMIT`] rows
/// and columns, a window of that many, with buttons to move it.
pub fn table(out: &mut String, t: &Table, id: &str, marks: &Marks, windows: &mut Windows) {
    let (n, m) = (t.values.nrows(), t.values.ncols());
    let (rows, cols) = windows.shown(id, (n, m), marks.focus);
    out.push_str("<div class=\"matrix\">");
    if rows.len() < n || cols.len() < m {
        out.push_str("<p class=\"matrix-window small muted\">Too large to show whole: ");
        window_part(out, id, "rows", &rows, n);
        window_part(out, id, "columns", &cols, m);
        out.push_str("</p>");
    }
    let _ = write!(
        out,
        "<div class=\"matrix-scroll\"><table class=\"matrix-table\" id=\"{id}\" data-rows=\"{n}\" data-cols=\"{m}\"><caption>"
    );
    escape(out, &t.title);
    out.push_str("</caption><thead><tr><th></th>");
    for j in cols.clone() {
        out.push_str("<th scope=\"col\">");
        escape(out, &t.column_names[j]);
        out.push_str("</th>");
    }
    out.push_str("</tr></thead><tbody>");
    for i in rows {
        let row_hl = marks.rows.as_ref().is_some_and(|r| r.contains(&i));
        let _ = write!(
            out,
            "<tr{}><th scope=\"row\">",
            if row_hl { " class=\"hl\"" } else { "" }
        );
        escape(out, &t.row_names[i]);
        out.push_str("</th>");
        for j in cols.clone() {
            let c = t.cell(i, j);
            let v = t.values[(i, j)];
            let class = [
                match c.emphasis {
                    Emphasis::Zero => "zero",
                    Emphasis::Small => "small-value",
                    Emphasis::Normal => "",
                },
                if marks.cells.contains(&(i, j)) {
                    "hl"
                } else {
                    ""
                },
                if marks.bars == Some(j) { "bar" } else { "" },
            ]
            .join(" ");
            let _ = write!(
                out,
                "<td class=\"{}\" data-i=\"{i}\" data-j=\"{j}\" data-value=\"{v}\"",
                class.trim()
            );
            if marks.bars == Some(j) {
                let _ = write!(out, " style=\"--bar: {:.1}%\"", v.clamp(0.0, 100.0));
            }
            if marks.focusable && c.emphasis != Emphasis::Zero {
                out.push_str(" tabindex=\"0\"");
            }
            let _ = write!(out, ">{}</td>", c.text);
        }
        out.push_str("</tr>");
    }
    out.push_str("</tbody></table></div></div>");
}

/// A list of sentences.
fn list(out: &mut String, class: &str, id: &str, items: &[String]) {
    let _ = write!(out, "<ul class=\"{class}\" id=\"{id}\">");
    for item in items {
        element(out, "li", "", item);
    }
    out.push_str("</ul>");
}

/// What the Method view shows besides the steps' own tables.
pub struct MethodInput<'a> {
    pub steps: &'a MethodSteps,
    /// The springs' ids, in model order.
    pub ids: &'a [String],
    /// The spring chosen (index), whose part is shown and highlighted.
    pub spring: Option<usize>,
    /// Step 5's damping of each mode ([`super::glass::damping_table`]).
    pub damping: &'a Table,
    /// Step 6's table of each mode at the cursor ([`super::glass::amplitude_table`]).
    pub amplitudes: &'a Table,
    pub cursor_hz: f64,
}

/// The sentence under K before an entry is pointed at.
pub const SOURCES_PROMPT: &str =
    "Point at an entry of K (or tab to it) to see the springs that make it up.";

/// The Method view: the paper's steps, each a section with a heading, a line and its tables.
/// One text per section, so that the page replaces only the sections that change (step 6
/// follows the chart's cursor).
pub fn method(v: &MethodInput, windows: &mut Windows) -> Vec<String> {
    let s = v.steps;
    let plain = Marks::default();
    let spring = v.spring.filter(|&i| i < s.springs.len());
    let mut sections = Vec::with_capacity(6);
    let mut text = String::new();
    let out = &mut text;
    step(
        out,
        "1. Mass matrix M",
        "Each body's mass on its x and y, its inertia J (kg·m²) on its rotation; a guide removes the DOFs it holds.",
    );
    table(out, &s.mass, "method-M", &plain, windows);
    out.push_str("</section>");
    sections.push(std::mem::take(out));

    step(
        out,
        "2. Each spring: its rows of A and its block of G",
        "A spring's three rows of A give its deformation — along its own x and y, and its rotation — per unit motion of each DOF; G holds its stiffnesses k_x, k_y, k_r.",
    );
    out.push_str("<ul class=\"parts\" id=\"method-springs\" aria-label=\"Springs\">");
    for (i, id) in v.ids.iter().enumerate() {
        let on = spring == Some(i);
        let _ = write!(
            out,
            "<li><button type=\"button\" class=\"part{}\" data-spring=\"{i}\" aria-pressed=\"{on}\">",
            if on { " selected" } else { "" }
        );
        escape(out, id);
        out.push_str("</button></li>");
    }
    out.push_str("</ul>");
    let rows_of_a: Vec<usize>;
    let note = match spring {
        Some(i) => {
            rows_of_a = s.spring_rows_of_a(i).collect();
            format!(
                "“{}”: its rows Aₛ of A over its own DOFs (its other columns are zero), its block Gₛ of G, and its part Aₛᵀ Gₛ Aₛ, which adds to the entries of K it joins, highlighted in step 3. Its rows are highlighted in A and G below.",
                v.ids[i]
            )
        }
        None => {
            rows_of_a = Vec::new();
            if s.springs.is_empty() {
                "This model has no springs: K is zero.".to_owned()
            } else {
                "Choose a spring to see its own rows of A, its block of G and the entries of K it makes up.".to_owned()
            }
        }
    };
    element(out, "p", "small muted", &note);
    out.push_str("<div class=\"step-tables\">");
    if let Some(i) = spring {
        let (rows, g, part) = spring_block(s, i);
        table(out, &rows, "method-spring-A", &plain, windows);
        table(out, &g, "method-spring-G", &plain, windows);
        table(out, &part, "method-spring-part", &plain, windows);
    }
    let no_dofs: &[usize] = &[];
    let dofs = spring.map_or(no_dofs, |i| s.springs[i].dofs.as_slice());
    let marked = Marks {
        rows: spring.map(|i| s.spring_rows_of_a(i)),
        focus: (&rows_of_a, dofs),
        ..Marks::default()
    };
    table(out, &s.adjacency, "method-A", &marked, windows);
    let marked = Marks {
        focus: (&rows_of_a, no_dofs),
        ..marked
    };
    table(out, &s.stiffnesses, "method-G", &marked, windows);
    out.push_str("</div></section>");
    sections.push(std::mem::take(out));

    step(
        out,
        "3. Stiffness matrix K = AᵀGA",
        "The sum of every spring's part Aₛᵀ Gₛ Aₛ (K = AᵀGA): K is symmetric, and an entry is nonzero only where a spring joins the two DOFs.",
    );
    let entries = spring.map(|i| s.spring_entries(i)).unwrap_or_default();
    let marked = Marks {
        cells: &entries,
        focusable: true,
        focus: (dofs, dofs),
        ..Marks::default()
    };
    table(out, &s.stiffness, "method-K", &marked, windows);
    out.push_str("<p class=\"small sources\" id=\"method-sources\" aria-live=\"polite\">");
    out.push_str(SOURCES_PROMPT);
    out.push_str("</p></section>");
    sections.push(std::mem::take(out));

    let line = format!(
        "Rayleigh damping with α = {} 1/s and β = {} s{}.",
        sig(s.alpha, 4),
        sig(s.beta, 4),
        if s.dashpots.is_empty() {
            "; no dashpots, so C_d = 0"
        } else {
            ", plus the dashpots' C_d = A_dᵀG_dA_d, built as K is"
        }
    );
    step(out, "4. Damping matrix C = αM + βK + C_d", &line);
    out.push_str("<div class=\"step-tables\">");
    if !s.dashpots.is_empty() {
        table(out, &s.dashpot_damping, "method-Cd", &plain, windows);
    }
    table(out, &s.damping, "method-C", &plain, windows);
    out.push_str("</div></section>");
    sections.push(std::mem::take(out));

    step(
        out,
        "5. Modes: Φ, M̂ = ΦᵀMΦ, K̂ = ΦᵀKΦ, Ĉ = ΦᵀCΦ",
        "Kφ = ω²Mφ gives the mode shapes, the columns of Φ, scaled so that φᵀMφ = 1: then M̂ = I and K̂ = diag(ω²), and each mode is a one-DOF oscillator with ζ_i = Ĉ_ii/(2ω_i) — the coordinate transform at the heart of Rayleigh's method.",
    );
    out.push_str("<div class=\"step-tables\">");
    for (t, id) in [
        (&s.shapes, "method-Phi"),
        (&s.modal_mass, "method-Mhat"),
        (&s.modal_stiffness, "method-Khat"),
        (&s.modal_damping, "method-Chat"),
        (v.damping, "method-zeta"),
    ] {
        table(out, t, id, &plain, windows);
    }
    out.push_str("</div>");
    list(out, "small notes", "method-coupling", &coupling_notes(s));
    out.push_str("</section>");
    sections.push(std::mem::take(out));

    let title = format!("6. Each mode at the cursor, f = {} Hz", sig(v.cursor_hz, 4));
    step(
        out,
        &title,
        "w_i = f/f_i; the magnification 1/|1 − w² + 2iζw| and the phase lag θ_i = atan2(2ζw, 1 − w²); the modal force p_i = φ_iᵀF and coordinate q_i = p_i/(ω_i² − ω² + iωĈ_ii); the response X = Σ φ_i q_i. The last column is the solver's exact (ΦᵀMX)_i: the same unless dashpots couple the modes. Move the chart's cursor to change f.",
    );
    table(out, v.amplitudes, "method-modal", &plain, windows);
    out.push_str("</section>");
    sections.push(text);
    sections
}

/// The Energy view of mode i: each spring's share of its strain energy (with the first-order
/// effect of a stiffer spring), each body's share of its kinetic energy, the advice on which
/// spring to stiffen, and the sizing estimates beside the coupled frequencies.
pub fn energy(
    out: &mut String,
    model: &Model,
    energy: &Energy,
    estimates: &[Uncoupled],
    modes: &Modes,
    i: usize,
    windows: &mut Windows,
) {
    let Some(mode) = energy.modes.get(i) else {
        return;
    };
    let springs: Vec<String> = model.springs.iter().map(|l| l.id.clone()).collect();
    let bodies: Vec<String> = model.bodies.iter().map(|b| b.id.clone()).collect();
    let strain = strain_table(energy, &springs, i);
    out.push_str("<div class=\"energy\" id=\"energy-view\">");
    let title = match strain {
        None => format!("Mode {} (a rigid-body mode)", i + 1),
        Some(_) => format!("Mode {} at {} Hz", i + 1, sig(mode.frequency_hz, 4)),
    };
    element(out, "h3", "", &title);
    element(
        out,
        "p",
        "small",
        "Each spring stores ½ k δ² of the mode's strain energy, each body ½ m v² of its kinetic energy: their shares say where the mode lives, and a spring made 1 % stiffer raises the frequency by half its share, in %. Choose another mode in the frequency table.",
    );
    let mut advice = vec![super::advice::raise_mode(model, energy, i).unwrap_or_else(|| {
        "A rigid-body mode deforms no spring: it has no strain energy, and no spring moves its frequency from 0.".to_owned()
    })];
    if mode.is_repeated() {
        advice.push(format!(
            "Modes {} to {} share this frequency: their shapes are not unique, so the shares shown are theirs together.",
            mode.group.start + 1,
            mode.group.end
        ));
    }
    list(out, "advice", "energy-advice", &advice);
    out.push_str("<div class=\"step-tables\">");
    let bars = Marks {
        bars: Some(0),
        ..Marks::default()
    };
    if let Some(t) = &strain {
        table(out, t, "energy-springs", &bars, windows);
    }
    if let Some(t) = kinetic_table(energy, &bodies, i) {
        table(out, &t, "energy-bodies", &bars, windows);
    }
    out.push_str("</div>");
    element(out, "h3", "", "The paper's sizing estimate");
    element(
        out,
        "p",
        "small",
        "Each DOF's frequency with every other DOF held, √(K_jj/M_jj)/2π, as the paper's spreadsheet sizes the springs, beside the natural frequency of the same rank.",
    );
    table(
        out,
        &sizing_table(estimates, modes),
        "energy-uncoupled",
        &Marks::default(),
        windows,
    );
    element(out, "p", "small", &super::advice::uncoupled_note(estimates));
    out.push_str("</div>");
}

/// An order's colour as CSS: grey for the static part, then the chart's curve colours, as
/// the periodic charts draw it.
pub fn order_css(order: u32) -> String {
    match order {
        0 => "rgb(120,120,120)".to_owned(),
        n => {
            let c = super::chart_data::CURVE_COLOURS;
            let (r, g, b) = c[(n as usize - 1) % c.len()];
            format!("rgb({r},{g},{b})")
        }
    }
}

/// A legend entry: a line of the colour (dashed or solid) and the text.
fn legend_entry(out: &mut String, colour: &str, dashed: bool, text: &str) {
    let _ = write!(
        out,
        "<li><svg class=\"swatch\" width=\"30\" height=\"10\" aria-hidden=\"true\"><line x1=\"1\" y1=\"5\" x2=\"29\" y2=\"5\" stroke=\"{colour}\" stroke-width=\"{}\" stroke-dasharray=\"{}\"/></svg>",
        if dashed { "1.5" } else { "3" },
        if dashed { "5 3" } else { "none" }
    );
    escape(out, text);
    out.push_str("</li>");
}

/// The Periodic view: the harmonics' bar chart (a canvas the page draws), the resonance
/// warnings (`None` while the damped poles are being computed), a choice of output and one
/// period of its response (a canvas, with the drawn samples of x(t) in `data-samples`) with
/// its legend.
pub fn periodic(
    out: &mut String,
    p: &PeriodicResponse,
    warnings: Option<&[String]>,
    probes: &[Probe],
    output: usize,
    period: Option<&OutputPeriod>,
) {
    out.push_str("<div class=\"periodic\" id=\"periodic-view\">");
    let title = format!(
        "The load's harmonics, base frequency {} Hz",
        sig(p.base_hz, 4)
    );
    element(out, "h3", "", &title);
    element(
        out,
        "p",
        "small",
        "f(t) = f₀ + Σ F_n cos(nωt + φ_n): a static part and harmonics at whole multiples of the base frequency; the number over a bar is its phase φ_n.",
    );
    out.push_str("<div class=\"plot-box\"><canvas id=\"periodic-harmonics\" class=\"plot-canvas\" role=\"img\" aria-label=\"Bar chart of the periodic load's harmonics: amplitude per order.\"></canvas></div>");
    let (class, items) = match warnings {
        None => (
            "small",
            vec!["Looking for resonances at the damped poles…".to_owned()],
        ),
        Some([]) => (
            "small",
            vec![
                "No harmonic lies within ±5 % of a natural frequency (or, where a dashpot acts on the mode, of its damped resonance)."
                    .to_owned(),
            ],
        ),
        Some(list) => ("small designer-warnings", list.to_vec()),
    };
    list(out, class, "periodic-warnings", &items);
    element(out, "h3", "", "One period of the response");
    element(
        out,
        "p",
        "small",
        "x(t) = K⁻¹f₀ + Σ Re(X_n e^(inωt)): each harmonic drives the machine at its own frequency, and the response is their sum (thick) over the static part.",
    );
    out.push_str("<label class=\"small\">output <select id=\"periodic-output\">");
    for (i, probe) in probes.iter().enumerate() {
        let _ = write!(
            out,
            "<option value=\"{i}\"{}>",
            if i == output { " selected" } else { "" }
        );
        escape(out, &probe.label);
        out.push_str("</option>");
    }
    out.push_str("</select></label>");
    if let Some(per) = period {
        match &per.total {
            Some(total) => {
                out.push_str("<div class=\"plot-box\"><canvas id=\"periodic-period\" class=\"plot-canvas\" role=\"img\" aria-label=\"");
                escape(
                    out,
                    &format!("One period of {}: the response and its parts.", per.label),
                );
                out.push_str("\" data-samples=\"");
                for (k, v) in total.iter().enumerate() {
                    let _ = write!(out, "{}{v}", if k > 0 { "," } else { "" });
                }
                out.push_str("\"></canvas></div>");
            }
            None => element(
                out,
                "p",
                "field-error",
                "Unbounded: a harmonic meets an undamped mode exactly, so the response grows without limit.",
            ),
        }
        let unit = per.unit;
        out.push_str("<ul class=\"legend periodic-legend\" id=\"periodic-parts\">");
        legend_entry(out, "rgb(20,32,43)", false, "x(t), the sum");
        legend_entry(
            out,
            &order_css(0),
            true,
            &format!("static part: {}", with_unit(per.static_part, unit)),
        );
        for part in &per.parts {
            let what = match part.response {
                Some(x) => format!(
                    "{}, phase {}°",
                    with_unit(x.amplitude, unit),
                    sig(x.phase_deg, 3)
                ),
                None => "unbounded (an undamped mode)".to_owned(),
            };
            let text = format!(
                "order {} ({} Hz): {what}",
                part.order,
                sig(part.frequency_hz, 4)
            );
            legend_entry(out, &order_css(part.order), true, &text);
        }
        out.push_str("</ul>");
    }
    out.push_str("</div>");
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::catalog;
    use crate::draw::glass::{amplitude_table, damping_table};
    use crate::draw::method::modal_amplitudes;
    use crate::solver::{Analysis, uncoupled};

    /// The `data-value`s of table `id` in `html`, by `(i, j)`.
    fn values(html: &str, id: &str) -> Vec<((usize, usize), f64)> {
        let start = html.find(&format!("id=\"{id}\"")).expect(id);
        let end = start + html[start..].find("</table>").unwrap();
        html[start..end]
            .split("<td ")
            .skip(1)
            .map(|cell| {
                let attr = |name: &str| {
                    let at = cell.find(&format!("{name}=\"")).unwrap() + name.len() + 2;
                    cell[at..at + cell[at..].find('"').unwrap()].to_owned()
                };
                (
                    (
                        attr("data-i").parse().unwrap(),
                        attr("data-j").parse().unwrap(),
                    ),
                    attr("data-value").parse().unwrap(),
                )
            })
            .collect()
    }

    #[test]
    fn escape_makes_model_text_inert() {
        let mut s = String::new();
        escape(&mut s, "<b>\"x\" & 'y'</b>");
        assert_eq!(s, "&lt;b&gt;&quot;x&quot; &amp; &#39;y&#39;&lt;/b&gt;");
    }

    fn method_html(slug: &str, spring: Option<usize>, windows: &mut Windows) -> String {
        let (_, model) = catalog::load(slug).unwrap();
        let a = Analysis::new(&model).unwrap();
        let steps = MethodSteps::new(&model, &a.assembly, &a.modes);
        let ids: Vec<String> = model.springs.iter().map(|l| l.id.clone()).collect();
        let exact: Vec<Option<f64>> = a.modes.damping.iter().map(|d| d.ratio).collect();
        let damping = damping_table(&steps, Some(&exact));
        let f = a.modes.frequency_hz(0);
        let amplitudes = amplitude_table(
            &modal_amplitudes(&model, &a.assembly, &a.modes, f),
            &a.modes,
        );
        method(
            &MethodInput {
                steps: &steps,
                ids: &ids,
                spring,
                damping: &damping,
                amplitudes: &amplitudes,
                cursor_hz: f,
            },
            windows,
        )
        .concat()
    }

    /// Every cell of K carries the solver's value in full, and a chosen spring's entries and
    /// rows are the ones highlighted.
    #[test]
    fn the_method_shows_k_in_full_and_marks_a_spring() {
        let (_, model) = catalog::load("paper-block-damper").unwrap();
        let a = Analysis::new(&model).unwrap();
        let steps = MethodSteps::new(&model, &a.assembly, &a.modes);
        let html = method_html("paper-block-damper", Some(2), &mut Windows::default());
        let k = values(&html, "method-K");
        let n = a.assembly.len();
        assert_eq!(k.len(), n * n);
        for ((i, j), v) in k {
            assert_eq!(v, a.assembly.stiffness[(i, j)]);
        }
        let start = html.find("id=\"method-K\"").unwrap();
        let end = start + html[start..].find("</table>").unwrap();
        let marked: Vec<(usize, usize)> = html[start..end]
            .split("<td ")
            .filter(|c| c.starts_with("class=\"") && c.split('"').nth(1).unwrap().contains("hl"))
            .map(|c| {
                let num = |name: &str| -> usize {
                    let at = c.find(&format!("{name}=\"")).unwrap() + name.len() + 2;
                    c[at..at + c[at..].find('"').unwrap()].parse().unwrap()
                };
                (num("data-i"), num("data-j"))
            })
            .collect();
        assert_eq!(marked, steps.spring_entries(2));
        assert_eq!(
            html.matches("<tr class=\"hl\">").count(),
            6,
            "three rows of A and three of G"
        );
        assert!(html.contains("data-spring=\"2\" aria-pressed=\"true\""));
        assert!(html.contains("id=\"method-spring-part\""));
        // Without a spring nothing is marked.
        let plain = method_html("paper-block-damper", None, &mut Windows::default());
        assert!(!plain.contains("class=\"hl\"") && !plain.contains(" hl\""));
    }

    /// A 30-body chain's tables show a window of 12 and say so; choosing a spring at the far
    /// end moves K's window to its DOFs, and the buttons move it back.
    #[test]
    fn large_tables_show_a_window() {
        let file = crate::catalog::generated_chain(30, false);
        let model = Model::check(&file).unwrap();
        let a = Analysis::new(&model).unwrap();
        assert_eq!(a.assembly.len(), 90);
        let steps = MethodSteps::new(&model, &a.assembly, &a.modes);
        let ids: Vec<String> = model.springs.iter().map(|l| l.id.clone()).collect();
        let damping = damping_table(&steps, None);
        let amplitudes = amplitude_table(
            &modal_amplitudes(&model, &a.assembly, &a.modes, 1.0),
            &a.modes,
        );
        let mut windows = Windows::default();
        let last = model.springs.len() - 1;
        let render = |spring, windows: &mut Windows| {
            method(
                &MethodInput {
                    steps: &steps,
                    ids: &ids,
                    spring,
                    damping: &damping,
                    amplitudes: &amplitudes,
                    cursor_hz: 1.0,
                },
                windows,
            )
            .concat()
        };
        let html = render(None, &mut windows);
        assert!(html.contains("Too large to show whole"));
        let k = values(&html, "method-K");
        assert_eq!(k.len(), TABLE_LIMIT * TABLE_LIMIT);
        assert!(html.contains("rows 1–12 of 90"));
        let html = render(Some(last), &mut windows);
        let k = values(&html, "method-K");
        let dofs = &steps.springs[last].dofs;
        assert!(dofs.iter().all(|d| k.iter().any(|((i, _), _)| i == d)));
        // The window stays where the student moves it, though the spring is still chosen.
        windows.shift("method-K rows -1");
        let html = render(Some(last), &mut windows);
        let first_row = values(&html, "method-K")[0].0.0;
        assert!(first_row < dofs[0], "{first_row}");
        assert!(html.len() < 400_000, "{} bytes", html.len());
    }

    #[test]
    fn the_energy_view_has_the_shares_and_the_estimates() {
        let (_, model) = catalog::load("paper-block-damper").unwrap();
        let a = Analysis::new(&model).unwrap();
        let e = Energy::new(&model, &a.assembly, &a.modes);
        let estimates = uncoupled(&a.assembly);
        let mut out = String::new();
        energy(
            &mut out,
            &model,
            &e,
            &estimates,
            &a.modes,
            1,
            &mut Windows::default(),
        );
        let shares = values(&out, "energy-springs");
        for ((s, c), v) in shares {
            if c == 0 {
                let share = e.modes[1].springs.as_ref().unwrap()[s].share;
                assert!((v - 100.0 * share).abs() < 1e-9);
            }
        }
        assert!(out.contains("To raise mode 2"));
        assert_eq!(values(&out, "energy-uncoupled").len(), 3 * a.modes.len());
    }

    #[test]
    fn the_periodic_view_carries_its_samples() {
        let (_, model) = catalog::load("engine-mount").unwrap();
        let a = Analysis::new(&model).unwrap();
        let p = crate::solver::periodic_response(
            &model,
            &a.assembly,
            &a.modes,
            a.poles.as_ref().unwrap(),
            128,
        )
        .unwrap();
        let probes = crate::doc::chart_probes(&model);
        let per = crate::draw::periodic::output_period(&model, &a.assembly, &p, &probes[0]);
        let warnings = crate::draw::periodic::near_resonance_warnings(&p.near_resonance);
        let mut out = String::new();
        periodic(&mut out, &p, Some(&warnings), &probes, 0, Some(&per));
        let at = out.find("data-samples=\"").unwrap() + 14;
        let samples: Vec<f64> = out[at..at + out[at..].find('"').unwrap()]
            .split(',')
            .map(|v| v.parse().unwrap())
            .collect();
        assert_eq!(&samples, per.total.as_ref().unwrap());
        assert!(out.contains("designer-warnings") && out.contains("Order 2"));
        assert_eq!(out.matches("<li><svg").count(), 2 + per.parts.len());
        assert!(out.contains("engine bounce"));
    }
}
