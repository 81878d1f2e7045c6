//! The fields of the model's sections (name and description, Rayleigh damping, the frequency
//! range) and of an output.

use super::{Access, Ctx, Field, always, never, set_coordinate};
use crate::model::{AnalysisFile, Axis, ModelFile, OutputFile, RayleighFile, Spacing};

fn text_or_none(s: &str) -> Option<String> {
    let t = s.trim();
    (!t.is_empty()).then(|| t.to_owned())
}

pub(crate) const MODEL_FIELDS: &[Field<ModelFile>] = &[
    Field {
        key: "name",
        label: "model name",
        unit: "",
        applies: always,
        derived: never,
        access: Access::Text {
            get: |f| f.name.clone().unwrap_or_default(),
            set: |f, v| f.name = text_or_none(v),
        },
    },
    Field {
        key: "description",
        label: "description",
        unit: "",
        applies: always,
        derived: never,
        access: Access::Text {
            get: |f| f.description.clone().unwrap_or_default(),
            set: |f, v| f.description = text_or_none(v),
        },
    },
];

pub(crate) const RAYLEIGH_FIELDS: &[Field<RayleighFile>] = &[
    Field {
        key: "alpha",
        label: "α (mass)",
        unit: "1/s",
        applies: always,
        derived: never,
        access: Access::Number {
            get: |r, _| r.alpha.unwrap_or(0.0),
            set: |r, v, _| r.alpha = Some(v),
        },
    },
    Field {
        key: "beta",
        label: "β (stiffness)",
        unit: "s",
        applies: always,
        derived: never,
        access: Access::Number {
            get: |r, _| r.beta.unwrap_or(0.0),
            set: |r, v, _| r.beta = Some(v),
        },
    },
];

pub(crate) const ANALYSIS_FIELDS: &[Field<AnalysisFile>] = &[
    Field {
        key: "f_min_hz",
        label: "from",
        unit: "Hz",
        applies: always,
        derived: never,
        access: Access::Number {
            get: |_, ctx| ctx.model.sweep.f_min_hz,
            set: |a, v, _| a.f_min_hz = Some(v),
        },
    },
    Field {
        key: "f_max_hz",
        label: "to",
        unit: "Hz",
        applies: always,
        derived: never,
        access: Access::Number {
            get: |_, ctx| ctx.model.sweep.f_max_hz,
            set: |a, v, _| a.f_max_hz = Some(v),
        },
    },
    Field {
        key: "points",
        label: "points",
        unit: "",
        applies: always,
        derived: never,
        access: Access::Number {
            get: |_, ctx| ctx.model.sweep.points as f64,
            // A fraction or a negative count is u64::MAX, which the check refuses as no whole
            // number from 2 to the most points.
            set: |a, v, _| {
                a.points = Some(if v.fract() == 0.0 && (0.0..1e15).contains(&v) {
                    v as u64
                } else {
                    u64::MAX
                })
            },
        },
    },
    Field {
        key: "excitation_hz",
        label: "opening excitation",
        unit: "Hz",
        applies: always,
        derived: |a| a.excitation_hz.is_none(),
        access: Access::Number {
            // Not set, it has no value here ("—"): the page opens on the first natural
            // frequency, which the note says (the middle of the range it showed was neither).
            get: |a, _| a.excitation_hz.unwrap_or(f64::NAN),
            set: |a, v, _| a.excitation_hz = Some(v),
        },
    },
    Field {
        key: "spacing",
        label: "spacing",
        unit: "",
        applies: always,
        derived: never,
        access: Access::Choice {
            options: |_| {
                vec![
                    ("linear".to_owned(), "linear".to_owned()),
                    ("log".to_owned(), "logarithmic".to_owned()),
                ]
            },
            get: |a| match a.spacing.unwrap_or(Spacing::Linear) {
                Spacing::Linear => "linear".to_owned(),
                Spacing::Log => "log".to_owned(),
            },
            set: |a, v, _| {
                a.spacing = Some(if v == "log" {
                    Spacing::Log
                } else {
                    Spacing::Linear
                });
                Ok(())
            },
        },
    },
];

fn output_centre(o: &OutputFile, ctx: &Ctx) -> [f64; 2] {
    ctx.model
        .body_index(&o.body)
        .map(|j| ctx.model.bodies[j].centre)
        .unwrap_or_default()
}

pub(crate) const OUTPUT_FIELDS: &[Field<OutputFile>] = &[
    Field {
        key: "body",
        label: "body",
        unit: "",
        applies: always,
        derived: never,
        access: Access::Choice {
            options: |ctx| {
                ctx.file
                    .bodies
                    .iter()
                    .map(|b| (b.id.clone(), format!("body “{}”", b.id)))
                    .collect()
            },
            get: |o| o.body.clone(),
            set: |o, v, _| {
                o.body = v.to_owned();
                Ok(())
            },
        },
    },
    Field {
        key: "axis",
        label: "motion",
        unit: "",
        applies: always,
        derived: never,
        access: Access::Choice {
            options: |_| {
                vec![
                    ("x".to_owned(), "x (horizontal)".to_owned()),
                    ("y".to_owned(), "y (vertical)".to_owned()),
                    ("rz".to_owned(), "rz (rotation)".to_owned()),
                ]
            },
            get: |o| o.axis.name().to_owned(),
            set: |o, v, _| {
                o.axis = Axis::parse(v).ok_or_else(|| format!("unknown axis “{v}”"))?;
                Ok(())
            },
        },
    },
    Field {
        key: "at.x",
        label: "point x",
        unit: "m",
        applies: always,
        derived: |o| o.at.is_none(),
        access: Access::Number {
            get: |o, ctx| o.at.unwrap_or_else(|| output_centre(o, ctx))[0],
            set: |o, v, ctx| {
                let c = output_centre(o, ctx);
                set_coordinate(&mut o.at, 0, v, c)
            },
        },
    },
    Field {
        key: "at.y",
        label: "point y",
        unit: "m",
        applies: always,
        derived: |o| o.at.is_none(),
        access: Access::Number {
            get: |o, ctx| o.at.unwrap_or_else(|| output_centre(o, ctx))[1],
            set: |o, v, ctx| {
                let c = output_centre(o, ctx);
                set_coordinate(&mut o.at, 1, v, c)
            },
        },
    },
    Field {
        key: "label",
        label: "label",
        unit: "",
        applies: always,
        derived: never,
        access: Access::Text {
            get: |o| o.label.clone().unwrap_or_default(),
            set: |o, v| o.label = text_or_none(v),
        },
    },
];
