//! What the corpus examples (`corpus.rs`, `flights.rs`) print alike: percentiles and the
//! table rows that list seeds. Not an example itself (cargo builds `examples/*.rs` only).

/// The nearest-rank `q`-quantile of `sorted` (NaN when empty).
pub fn percentile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let k = ((sorted.len() as f64 - 1.0) * q).round() as usize;
    sorted[k.min(sorted.len() - 1)]
}

/// `median A, p95 B, max C` of `values` (sorted here), with `decimals` decimals.
pub fn median_p95_max(values: &mut [f64], decimals: usize) -> String {
    values.sort_by(f64::total_cmp);
    format!(
        "median {:.d$}, p95 {:.d$}, max {:.d$}",
        percentile(values, 0.5),
        percentile(values, 0.95),
        values.last().copied().unwrap_or(f64::NAN),
        d = decimals
    )
}

/// The table row `| LABEL | N (seeds S1, S2, ...) |`, the first `shown` seeds listed.
pub fn seeds_row(label: &str, seeds: &[u64], shown: usize) -> String {
    let list: Vec<String> = seeds.iter().take(shown).map(u64::to_string).collect();
    format!("| {label} | {} (seeds {}) |", seeds.len(), list.join(", "))
}
