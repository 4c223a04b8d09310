//! `emit::read_plan` on mutations of a valid plan.
//!
//! The input edits the plan of [`SEED_MISSION`] as written by `emit::plan_json`; its first
//! byte says how:
//!
//! * `0 mod 3`: edits of the JSON value, each a path (a child chosen at each level) and an
//!   action: a number nudged by a relative step (down to the readers' tolerances) or
//!   replaced, a value replaced by another type, removed, an array element duplicated or two
//!   swapped;
//! * `1 mod 3`: byte edits of the text (at an offset, delete a few bytes, insert a few);
//! * `2 mod 3`: the rest of the input is the whole document.
//!
//! Property: `read_plan` returns, a refusal's labels point inside the mission text and it
//! renders, and an accepted plan writes and reads back equal (what was accepted is what
//! verification saw).

use super::{assert_labels_inside, Bytes};
use crate::emit::{plan_json, read_plan as read};
use crate::ir::Mission;
use crate::plan::Plan;
use serde_json::Value;

/// The mission whose plan is mutated: two inspection points beside a pier, one tour, the fast
/// planner (a plan of about 100 kB of JSON).
pub const SEED_MISSION: &str = include_str!("seed.mission");

/// The seed mission, checked, its plan and the plan's JSON (built once per process).
pub struct PlanSeed {
    pub source: &'static str,
    pub mission: Mission,
    pub plan: Plan,
    pub text: String,
    value: Value,
}

impl PlanSeed {
    /// Checks and plans [`SEED_MISSION`]; panics if it does not (a bug, not an input).
    pub fn new() -> PlanSeed {
        let outcome = crate::check_source(SEED_MISSION);
        let mission = outcome
            .mission
            .unwrap_or_else(|| panic!("the seed mission checks: {:?}", outcome.problems));
        let plan = crate::plan::compile(&mission)
            .unwrap_or_else(|e| panic!("the seed mission plans: {e}"));
        let text = plan_json(&plan).unwrap_or_else(|e| panic!("the seed plan emits: {e}"));
        let value = serde_json::from_str(&text).unwrap_or_else(|e| panic!("the plan is JSON: {e}"));
        PlanSeed {
            source: SEED_MISSION,
            mission,
            plan,
            text,
            value,
        }
    }
}

impl Default for PlanSeed {
    fn default() -> Self {
        PlanSeed::new()
    }
}

/// The property (module doc).
pub fn read_plan(seed: &PlanSeed, data: &[u8]) {
    let mut bytes = Bytes::new(data);
    let text = match bytes.byte() % 3 {
        0 => {
            let mut value = seed.value.clone();
            while !bytes.is_empty() {
                edit_value(&mut value, &mut bytes);
            }
            value.to_string()
        }
        1 => {
            let mut text = seed.text.clone().into_bytes();
            while !bytes.is_empty() {
                let at = bytes.below(text.len() + 1);
                let cut = usize::from(bytes.byte() % 8).min(text.len() - at);
                let insert = bytes.slice(8);
                text.splice(at..at + cut, insert.iter().copied());
            }
            String::from_utf8_lossy(&text).into_owned()
        }
        _ => String::from_utf8_lossy(bytes.rest()).into_owned(),
    };
    match read(&text, &seed.mission) {
        Err(e) => assert_labels_inside(seed.source, &e, true),
        Ok(plan) => {
            let again = plan_json(&plan)
                .unwrap_or_else(|e| panic!("an accepted plan does not write back: {e}"));
            let reread = read(&again, &seed.mission);
            assert!(
                reread.as_ref() == Ok(&plan),
                "an accepted plan does not read back equal: {:?}",
                reread.err()
            );
        }
    }
}

/// One edit of the document (module doc).
fn edit_value(root: &mut Value, bytes: &mut Bytes<'_>) {
    // Walk down: each byte picks a child; a byte below 32 stops early.
    let mut node = root;
    for _ in 0..12 {
        let pick = bytes.byte();
        if pick < 32 {
            break;
        }
        let len = match &*node {
            Value::Array(a) => a.len(),
            Value::Object(o) => o.len(),
            _ => 0,
        };
        if len == 0 {
            break;
        }
        let i = usize::from(pick) % len;
        node = match node {
            Value::Array(a) => &mut a[i],
            Value::Object(o) => match o.values_mut().nth(i) {
                Some(v) => v,
                None => return,
            },
            _ => return,
        };
    }
    let action = bytes.byte();
    match action % 8 {
        // A relative nudge of a number, from 1e-15 to 10.
        0 | 1 => {
            if let Some(x) = node.as_f64() {
                let exponent = -15 + i32::from(bytes.byte() % 17);
                let sign = if bytes.byte() % 2 == 0 { 1.0 } else { -1.0 };
                let nudged = x + sign * 10f64.powi(exponent) * x.abs().max(1e-3);
                if let Some(n) = serde_json::Number::from_f64(nudged) {
                    *node = Value::Number(n);
                }
            }
        }
        2 => {
            let replacement = [0.0, -0.0, 1.0, -1.0, 1e-300, 1e300, -1e300, 0.5, 1e9];
            let x = replacement[bytes.below(replacement.len())];
            if let Some(n) = serde_json::Number::from_f64(x) {
                *node = Value::Number(n);
            }
        }
        3 => *node = Value::from(i64::from(bytes.u16() as i16)),
        4 => {
            *node = match bytes.byte() % 5 {
                0 => Value::Null,
                1 => Value::Bool(true),
                2 => Value::String(bytes.text(16)),
                3 => Value::Array(Vec::new()),
                _ => Value::Object(serde_json::Map::new()),
            }
        }
        // Remove a child of an array or object.
        5 => match node {
            Value::Array(a) if !a.is_empty() => {
                let i = bytes.below(a.len());
                a.remove(i);
            }
            Value::Object(o) if !o.is_empty() => {
                let i = bytes.below(o.len());
                if let Some(key) = o.keys().nth(i).cloned() {
                    o.remove(&key);
                }
            }
            _ => {}
        },
        6 => {
            if let Value::Array(a) = node {
                if !a.is_empty() {
                    let i = bytes.below(a.len());
                    let copy = a[i].clone();
                    a.insert(i, copy);
                }
            }
        }
        _ => {
            if let Value::Array(a) = node {
                if a.len() >= 2 {
                    let i = bytes.below(a.len());
                    let j = bytes.below(a.len());
                    a.swap(i, j);
                }
            }
        }
    }
}
