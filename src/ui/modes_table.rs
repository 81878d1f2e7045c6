//! The natural-frequency table: f, ζ, the dominant motion of each mode and the spring that
//! holds most of its strain energy; a row selects the mode for the animation, a frequency moves
//! the chart's cursor to it, and the line
//! under the table says which spring to stiffen to raise the selected mode most.

use yew::prelude::*;

use super::StateHandle;
use super::results::Results;
use crate::doc::{Action, Animation, AppState};
use crate::draw::format::sig;
use crate::solver::modes::describe;

#[derive(Properties, PartialEq)]
pub struct Props {
    pub results: Results,
}

#[component]
pub fn ModesTable(props: &Props) -> Html {
    let state = use_context::<StateHandle>().expect("state context");
    // Another model opens at the top of its table (the box kept its scroll: a one-mode model
    // opened after scrolling showed its advice, its row scrolled past).
    let box_ref = use_node_ref();
    {
        let box_ref = box_ref.clone();
        use_effect_with(state.document, move |_| {
            if let Some(b) = box_ref.cast::<web_sys::Element>() {
                b.set_scroll_top(0);
            }
        });
    }
    let Ok(analysis) = props.results.analysis.as_ref() else {
        return html! { <p class="muted">{ "No modes: the model could not be analysed." }</p> };
    };
    let modes = &analysis.modes;
    let advice = crate::draw::advice::missing(&props.results.model, analysis)
        .map(|text| html! { <p class="advice" id="model-advice" role="status">{ text }</p> });
    let mounts = crate::draw::advice::detached_note(&state.file, &state.model)
        .map(|text| html! { <p class="advice" id="mount-advice" role="status">{ text }</p> });
    if modes.is_empty() {
        return html! { <div class="modes" ref={box_ref}>{ for advice }{ for mounts }</div> };
    }
    let proportional = modes.proportional;
    let raise = props
        .results
        .mode_energy(state.view.mode)
        .and_then(|e| crate::draw::advice::raise(&props.results.model, &e, state.view.mode));
    let selected = (state.view.animation == Animation::Mode).then_some(state.view.mode);
    html! {
        <div class="modes" ref={box_ref}>
            { for advice }
            { for mounts }
            <ModeRows results={props.results.clone()} {selected} dispatch={state.dispatcher()} />
            if let Some(text) = raise {
                <p class="small raise-mode" id="raise-mode">{ text }</p>
            }
            <p class="muted small">
                { if proportional { "Rayleigh damping: ζ = α/(2ω) + βω/2." } else { "With dashpots: ζ from the state-space eigenvalues." } }
                if modes.rigid_count() > 0 {
                    { format!(" {} rigid-body mode(s): the model is free to move that way.", modes.rigid_count()) }
                }
            </p>
        </div>
    }
}

/// A model of up to this many modes gets its whole table at once.
const CHUNK: usize = 200;

/// Rows built per task in a larger model's table (the 500-body chain has 1500 modes), each
/// chunk in its own task so that input is answered between them: a row costs up to about a
/// millisecond there (its dominant spring), and chunks of 200 made tasks of 200 ms.
const LARGE_CHUNK: usize = 40;

#[derive(Properties, PartialEq)]
struct RowsProps {
    results: Results,
    /// The animated mode, if a mode is animated.
    selected: Option<usize>,
    dispatch: UseReducerDispatcher<AppState>,
}

/// The table itself: one row per mode, in chunks (all at once up to [`CHUNK`] modes, else of
/// [`LARGE_CHUNK`] rows), each its own component,
/// so that a new selection rebuilds only the rows it changes. Compared by the results'
/// revision and the selected mode, so that a drag (a new document on every pointer move,
/// results one frame later) rebuilds its rows once per analysis rather than on every change
/// of the page. `aria-busy` is true until every row and each mode's exact damping are there.
#[component]
fn ModeRows(props: &RowsProps) -> Html {
    let revision = props.results.key.revision;
    let total = props
        .results
        .analysis
        .as_ref()
        .as_ref()
        .map_or(0, |a| a.modes.len());
    // How many rows are built, and for which analysis: a new one starts again from one chunk.
    let chunk = if total <= CHUNK { CHUNK } else { LARGE_CHUNK };
    let built = use_state(|| (revision, chunk));
    let count = if built.0 == revision { built.1 } else { chunk }.min(total);
    {
        let built = built.clone();
        use_effect_with(
            (revision, count, total),
            move |&(revision, count, total)| {
                if count < total {
                    super::soon(move || built.set((revision, count + chunk)));
                }
            },
        );
    }
    let chunks = (0..count).step_by(chunk).map(|start| {
        let rows = start..(start + chunk).min(count);
        let selected = props.selected.filter(|s| rows.contains(s));
        html! {
            <RowChunk key={start} results={props.results.clone()} {rows}
                {selected} dispatch={props.dispatch.clone()} />
        }
    });
    let busy = props.results.damping().is_none() || count < total;
    html! {
        <table class="modes-table" id="modes-table" role="table" aria-busy={busy.to_string()}>
                <thead role="rowgroup">
                    <tr role="row"><th scope="col" role="columnheader">{ "mode" }</th><th scope="col" class="num" role="columnheader">{ "f (Hz)" }</th><th scope="col" class="num" role="columnheader">{ "ζ" }</th><th scope="col" role="columnheader">{ "motion" }</th><th scope="col" role="columnheader" title="the spring holding the largest share of the mode's strain energy">{ "most strain in" }</th></tr>
                </thead>
                <tbody role="rowgroup">{ for chunks }</tbody>
            </table>
    }
}

#[derive(Properties)]
struct ChunkProps {
    /// Compared by what the rows show: the analysis (its revision) and whether its exact
    /// damping is in.
    results: Results,
    rows: std::ops::Range<usize>,
    /// The animated mode, if it is one of these rows.
    selected: Option<usize>,
    dispatch: UseReducerDispatcher<AppState>,
}

impl PartialEq for ChunkProps {
    fn eq(&self, other: &Self) -> bool {
        let shown = |p: &Self| (p.results.key.revision, p.results.key.refined);
        (shown(self), &self.rows, self.selected) == (shown(other), &other.rows, other.selected)
    }
}

/// Rows `rows` of the table.
#[component]
fn RowChunk(props: &ChunkProps) -> Html {
    let Ok(analysis) = props.results.analysis.as_ref() else {
        return Html::default();
    };
    let modes = &analysis.modes;
    // Exact damping; with dashpots it arrives a moment after the frequencies.
    let damping = props.results.damping();
    let rows = props.rows.clone().filter(|&i| i < modes.len()).map(|i| {
        let selected = props.selected == Some(i);
        let onclick = {
            let dispatch = props.dispatch.clone();
            Callback::from(move |_| {
                dispatch.dispatch(Action::SelectMode(i));
                dispatch.dispatch(Action::SetAnimation(Animation::Mode));
            })
        };
        let zeta = match damping.map(|d| d[i]) {
            _ if modes.rigid[i] => "—".to_owned(),
            None => "…".to_owned(),
            Some(d) => match (d.ratio, d.overdamped) {
                (Some(z), _) => format!("{} %", sig(100.0 * z, 3)),
                (None, true) => "overdamped".to_owned(),
                _ => "—".to_owned(),
            },
        };
        let f_i = modes.frequency_hz(i);
        // A natural frequency moves the chart's cursor there (its read-out then shows the
        // response at resonance).
        let frequency = if modes.rigid[i] {
            html! { { "0 (rigid)" } }
        } else {
            let dispatch = props.dispatch.clone();
            let to_cursor = Callback::from(move |_| dispatch.dispatch(Action::SetExcitation(f_i)));
            html! {
                <button type="button" class="link-button cursor-to" onclick={to_cursor}
                    title="Move the chart's cursor to this frequency"
                    aria-label={format!("Move the cursor to mode {}, {} Hz", i + 1, sig(f_i, 4))}>{ sig(f_i, 4) }</button>
            }
        };
        html! {
            <tr class={classes!(selected.then_some("selected"), modes.rigid[i].then_some("rigid"))}
                data-mode={(i + 1).to_string()} role="row">
                <td role="cell">
                    <button type="button" class="row-button" onclick={onclick} aria-pressed={selected.to_string()}
                        aria-label={format!("Animate mode {}", i + 1)}>{ i + 1 }</button>
                </td>
                <td class="num frequency" role="cell">{ frequency }</td>
                <td class="num" role="cell">{ zeta }</td>
                <td class="motion" role="cell">{ describe(&analysis.assembly, modes, i) }</td>
                <td class="dominant" role="cell">{ props.results.dominant(i).unwrap_or_else(|| "—".to_owned()) }</td>
            </tr>
        }
    });
    html! { <>{ for rows }</> }
}
