use windborne::montecarlo::MonteCarlo;
use windborne::scenario::kordi_scenario;
fn main() {
    let n: u64 = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(20000);
    let mc = MonteCarlo::builder(kordi_scenario(0.0).unwrap())
        .flights(n)
        .seed(1)
        .threads(1)
        .build()
        .unwrap();
    let t = std::time::Instant::now();
    let s = mc.run_summary().unwrap();
    let dt = t.elapsed().as_secs_f64();
    println!(
        "{n} flights in {dt:.3} s = {:.0}/s, mean x {:.3}",
        n as f64 / dt,
        s.totals().landing_x.mean
    );
}
