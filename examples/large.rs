//! `cargo run --release --example large -- POINTS > FILE.mission`: the generated viaduct of
//! `missionc::corpus::large` with POINTS inspection points, for timing the command line on
//! large missions (`docs/performance.md`).

fn main() {
    let points = std::env::args().nth(1).map(|a| a.parse::<usize>());
    match points {
        Some(Ok(points)) if points > 0 => print!("{}", missionc::corpus::large::viaduct(points)),
        _ => {
            eprintln!("usage: large POINTS (a positive number of inspection points)");
            std::process::exit(2);
        }
    }
}
