//! Fewer points for the same path: the Ramer-Douglas-Peucker simplification (Douglas &
//! Peucker, *The Canadian Cartographer* 10(2), 1973) of a polyline in 3D. A ground station
//! flies straight lines between waypoints; every dropped sample lies within `tolerance_m` of
//! the segment that replaces it, so the straight lines stay within `tolerance_m` of the
//! planned samples.

use nalgebra::Vector3;

/// Distance from `p` to the segment `a`-`b`.
fn segment_distance(p: &Vector3<f64>, a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    let ab = b - a;
    let len2 = ab.norm_squared();
    if len2 == 0.0 {
        return (p - a).norm();
    }
    let t = ((p - a).dot(&ab) / len2).clamp(0.0, 1.0);
    (p - (a + ab * t)).norm()
}

/// Indices of the points kept, increasing, the first and the last always included (a single
/// point gives `[0]`, none gives `[]`). An explicit stack, not recursion: the depth is bounded
/// by the heap, not the thread's stack.
pub fn simplify(points: &[Vector3<f64>], tolerance_m: f64) -> Vec<usize> {
    let n = points.len();
    if n <= 2 {
        return (0..n).collect();
    }
    let mut keep = vec![false; n];
    keep[0] = true;
    keep[n - 1] = true;
    let mut stack = vec![(0, n - 1)];
    while let Some((first, last)) = stack.pop() {
        let (mut worst, mut at) = (0.0, first);
        for i in first + 1..last {
            let d = segment_distance(&points[i], &points[first], &points[last]);
            if d > worst {
                (worst, at) = (d, i);
            }
        }
        if worst > tolerance_m {
            keep[at] = true;
            stack.push((first, at));
            stack.push((at, last));
        }
    }
    (0..n).filter(|&i| keep[i]).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_straight_line_keeps_its_ends() {
        let line: Vec<_> = (0..50)
            .map(|i| Vector3::new(i as f64, 2.0 * i as f64, 0.5))
            .collect();
        assert_eq!(simplify(&line, 1e-6), vec![0, 49]);
    }

    #[test]
    fn every_dropped_point_is_within_the_tolerance_of_its_segment() {
        // A circle of radius 50 m sampled every degree, 0.2 m tolerance.
        let circle: Vec<_> = (0..=360)
            .map(|k| {
                let a = (k as f64).to_radians();
                Vector3::new(50.0 * a.cos(), 50.0 * a.sin(), k as f64 * 0.01)
            })
            .collect();
        let kept = simplify(&circle, 0.2);
        assert!(kept.len() < 100, "{}", kept.len());
        assert_eq!((kept[0], kept[kept.len() - 1]), (0, 360));
        for w in kept.windows(2) {
            for i in w[0]..=w[1] {
                assert!(segment_distance(&circle[i], &circle[w[0]], &circle[w[1]]) <= 0.2);
            }
        }
        // A chord of sagitta s is 2 sqrt(2 R s) = 8.9 m long at s = 0.2 m: the 314 m circle
        // needs at least 35 of them.
        assert!(kept.len() >= 35, "{}", kept.len());
    }

    #[test]
    fn tiny_inputs() {
        assert!(simplify(&[], 1.0).is_empty());
        assert_eq!(simplify(&[Vector3::zeros()], 1.0), vec![0]);
    }
}
