//! The VRPLIB reader (`route::vrplib::parse`) on any UTF-8 text.

use super::assert_labels_inside;
use crate::route::{self, solution, vrplib};

/// Instances up to this many clients are also solved (the exact method: microseconds).
const SOLVED_CLIENTS: usize = 6;

/// Read with and without capacities: a refusal is spanned inside the text and renders; an
/// instance has the file's dimension, and a small one is solved to a solution that
/// `route::solution::verify` accepts at the cost the solver reported, or refused with a
/// coded `route::*` error.
pub fn vrplib(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    for ignore_capacity in [false, true] {
        let read = match vrplib::parse(text, ignore_capacity) {
            Ok(read) => read,
            Err(e) => {
                assert_labels_inside(text, &e, !ignore_capacity);
                continue;
            }
        };
        let instance = &read.instance;
        assert!(instance.size() >= 1 && instance.size() <= vrplib::MAX_DIMENSION);
        if ignore_capacity {
            assert!(instance.capacity().is_none(), "capacity kept when ignored");
        }
        if instance.clients() > SOLVED_CLIENTS {
            continue;
        }
        let options = route::Options {
            time_limit: None,
            max_iterations: Some(20),
            max_stall: None,
            seed: 1,
        };
        match route::solve(instance, &options) {
            Ok(s) => {
                let cost = solution::verify(instance, &s.routes)
                    .unwrap_or_else(|v| panic!("the solver's routes {:?} break {v:?}", s.routes));
                assert!(
                    (cost - s.cost).abs() <= 1e-9 * (1.0 + cost.abs()),
                    "reported cost {} but the routes cost {cost}",
                    s.cost
                );
            }
            Err(e) => {
                use miette::Diagnostic;
                assert!(e.code().is_some(), "an uncoded routing error: {e:?}");
            }
        }
    }
}
