//! The air legs a wind iteration has built, by virtual target (`wind::solve_from` and its
//! retries with more circles).

use super::air::AirBase;
use super::timeline::Leg;
use super::GeometricError;
use nalgebra::Vector3;

/// Entries of a [`Memo`].
const MEMO: usize = 16;

/// The air legs of the first [`MEMO`] virtual targets evaluated by one `wind::solve_from`: its
/// retries with more circles start the root search again, and their first targets (`T = 0`,
/// the calm duration, its doublings) are the same. Each keeps its [`AirBase`] (the planar
/// construction and the climb, which do not depend on the circles asked for) and its leg with
/// the climb's own circles, which is also the leg for any smaller number asked for. Keyed by
/// the exact bits of the target, so a hit is the value the construction would compute again;
/// no allocation.
pub(crate) struct Memo {
    len: usize,
    entries: [Option<Entry>; MEMO],
}

struct Entry {
    key: [u64; 3],
    base: Result<AirBase, GeometricError>,
    leg: Option<Leg>,
}

impl Memo {
    pub(crate) fn new() -> Self {
        Memo {
            len: 0,
            entries: std::array::from_fn(|_| None),
        }
    }

    fn key(to_m: &Vector3<f64>) -> [u64; 3] {
        [to_m.x.to_bits(), to_m.y.to_bits(), to_m.z.to_bits()]
    }

    /// Keeps a target's base and leg with no extra circle, if there is room.
    pub(crate) fn seed(&mut self, to_m: &Vector3<f64>, base: AirBase, leg: Leg) {
        if let Some(slot) = self.entries.get_mut(self.len) {
            *slot = Some(Entry {
                key: Self::key(to_m),
                base: Ok(base),
                leg: Some(leg),
            });
            self.len += 1;
        }
    }

    /// The leg to `to_m` with at least `min_circles` circles: `leg_of(base_of(), min_circles)`,
    /// from the memo when it has it.
    pub(crate) fn leg(
        &mut self,
        to_m: &Vector3<f64>,
        min_circles: u32,
        base_of: impl FnOnce() -> Result<AirBase, GeometricError>,
        leg_of: impl Fn(&AirBase, u32) -> Result<Leg, GeometricError>,
    ) -> Result<Leg, GeometricError> {
        let key = Self::key(to_m);
        let found = self.entries[..self.len]
            .iter()
            .position(|e| e.as_ref().is_some_and(|e| e.key == key));
        let i = match found {
            Some(i) => i,
            None => {
                let base = base_of();
                let Some(slot) = self.entries.get_mut(self.len) else {
                    return leg_of(&base?, min_circles);
                };
                *slot = Some(Entry {
                    key,
                    base,
                    leg: None,
                });
                self.len += 1;
                self.len - 1
            }
        };
        let Some(entry) = self.entries[i].as_mut() else {
            return Err(GeometricError::NoConstruction);
        };
        let base = entry.base.as_ref().map_err(Clone::clone)?;
        if min_circles > base.circles() {
            return leg_of(base, min_circles);
        }
        if let Some(leg) = entry.leg {
            return Ok(leg);
        }
        let leg = leg_of(base, min_circles)?;
        entry.leg = Some(leg);
        Ok(leg)
    }
}
