//! The plan's samples as CSV, one row per sample, with a header ([`HEADER`]):
//! `tour` and `leg` are 1-based (empty for a track's reference), `from` and `to` the leg's
//! node names (empty for a reference), `t_s` the time since the leg's start and
//! `mission_time_s` the leg's start plus `t_s`; then the state of the kinematic model
//! (thesis 4.24) in the local ENU frame and the controls `u1, u2, u3` = `[γ', χ', V']`
//! (rad/s, rad/s, m/s²). Numbers are written in Rust's shortest form that reads back to the
//! same `f64`; a non-finite number is `emit::non_finite` with the path its field has in the
//! JSON plan.

use super::EmitError;
use crate::plan::compile::Plan;
use crate::plan::{Sample, Trajectory};

/// The header row.
pub const HEADER: [&str; 15] = [
    "tour",
    "leg",
    "from",
    "to",
    "t_s",
    "mission_time_s",
    "x_m",
    "y_m",
    "z_m",
    "path_angle_rad",
    "heading_rad",
    "speed_mps",
    "u1",
    "u2",
    "u3",
];

/// The JSON field of each numeric column (for the error's path).
const FIELDS: [&str; 11] = [
    "t_s",
    "t_s",
    "position_m[0]",
    "position_m[1]",
    "position_m[2]",
    "path_angle_rad",
    "heading_rad",
    "speed_mps",
    "control[0]",
    "control[1]",
    "control[2]",
];

fn numbers(s: &Sample, start_s: f64) -> [f64; 11] {
    let p = &s.position_m;
    [
        s.t_s,
        start_s + s.t_s,
        p.x,
        p.y,
        p.z,
        s.path_angle_rad,
        s.heading_rad,
        s.speed_mps,
        s.control.x,
        s.control.y,
        s.control.z,
    ]
}

fn rows(
    w: &mut ::csv::Writer<Vec<u8>>,
    labels: [String; 4],
    t: &Trajectory,
    start_s: f64,
    path: &str,
) -> Result<(), EmitError> {
    for (i, s) in t.samples.iter().enumerate() {
        let mut record: Vec<String> = labels.to_vec();
        for (x, field) in numbers(s, start_s).into_iter().zip(FIELDS) {
            if !x.is_finite() {
                return Err(EmitError::NonFinite {
                    path: format!("{path}.samples[{i}].{field}"),
                });
            }
            record.push(x.to_string());
        }
        w.write_record(&record)
            .map_err(|e| EmitError::Serialise(e.to_string()))?;
    }
    Ok(())
}

/// The samples (module doc), newline-terminated rows.
pub fn plan_csv(plan: &Plan) -> Result<String, EmitError> {
    let mut w = ::csv::WriterBuilder::new()
        .terminator(::csv::Terminator::Any(b'\n'))
        .from_writer(Vec::new());
    w.write_record(HEADER)
        .map_err(|e| EmitError::Serialise(e.to_string()))?;
    for (k, tour) in plan.tours.iter().enumerate() {
        for (l, leg) in tour.legs.iter().enumerate() {
            let name = |i: usize| {
                plan.nodes
                    .get(i)
                    .map_or("", |n| n.name.as_str())
                    .to_string()
            };
            let labels = [
                (k + 1).to_string(),
                (l + 1).to_string(),
                name(leg.from),
                name(leg.to),
            ];
            let path = format!("tours[{k}].legs[{l}]");
            rows(&mut w, labels, &leg.trajectory, leg.start_s, &path)?;
        }
    }
    if let Some(r) = &plan.reference {
        rows(&mut w, Default::default(), r, 0.0, "reference")?;
    }
    let bytes = w
        .into_inner()
        .map_err(|e| EmitError::Serialise(e.to_string()))?;
    String::from_utf8(bytes).map_err(|e| EmitError::Serialise(e.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_track_gives_one_row_per_sample_that_reads_back_exactly() {
        let mission = crate::check_source(include_str!("../../missions/tracking-line.mission"))
            .mission
            .expect("checks");
        let plan = crate::plan::compile(&mission).expect("plans");
        let text = plan_csv(&plan).expect("finite");
        let mut lines = text.lines();
        assert_eq!(lines.next(), Some(HEADER.join(",").as_str()));
        let r = plan.reference.as_ref().expect("a reference");
        let rows: Vec<&str> = lines.collect();
        assert_eq!(rows.len(), r.samples.len());
        for (row, s) in rows.iter().zip(&r.samples) {
            let cells: Vec<&str> = row.split(',').collect();
            assert_eq!(cells.len(), HEADER.len());
            assert_eq!(&cells[..4], &["", "", "", ""]);
            let read: Vec<f64> = cells[4..]
                .iter()
                .map(|c| c.parse().expect("number"))
                .collect();
            // Shortest round-trip formatting: the very same numbers.
            assert_eq!(read, numbers(s, 0.0).to_vec());
        }
    }

    #[test]
    fn a_non_finite_sample_is_refused_with_its_path() {
        let mission = crate::check_source(include_str!("../../missions/tracking-line.mission"))
            .mission
            .expect("checks");
        let mut plan = crate::plan::compile(&mission).expect("plans");
        if let Some(r) = plan.reference.as_mut() {
            r.samples[5].control.y = f64::INFINITY;
        }
        assert_eq!(
            plan_csv(&plan),
            Err(EmitError::NonFinite {
                path: "reference.samples[5].control[1]".into()
            })
        );
    }
}
