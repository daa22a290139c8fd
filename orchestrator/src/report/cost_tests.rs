//! Tests of the cost columns through the cells and texts that show them: they use
//! the table and the cell text above `cost`, so they live beside the report's
//! modules rather than inside `cost.rs`.

use super::collect::RunRow;
use super::cost::*;
use crate::report::format::text::cost_cell_text as cell_text;
use crate::store::resources::{Latency, Resources};

fn row(state: &str, res: Option<Resources>) -> RunRow {
    let mut r: RunRow = serde_json::from_value(serde_json::json!({
        "dataset": "d", "sequence": "s", "algorithm": "a", "trial": 0,
        "run_key": "k", "state": state, "dir": "d/s/a/k", "metrics": null,
    }))
    .expect("row");
    r.resources = res;
    r
}

fn res(cpu: f64, mem: u64, lat: f64, rtf: f64, paced: Option<bool>) -> Resources {
    Resources {
        wall_s: 10.0,
        cpu_s: Some(cpu),
        peak_memory_bytes: Some(mem),
        latency: Some(Latency {
            frames: 100,
            median_s: lat,
            p95_s: 2.0 * lat,
            max_s: 3.0 * lat,
            file: "extra/frame_times.txt".into(),
        }),
        real_time_factor: Some(rtf),
        paced,
        ..Default::default()
    }
}

#[test]
fn costs_are_median_min_max_over_the_completed_trials() {
    let rows = [
        row(
            "analysed",
            Some(res(4.0, 300_000_000, 0.030, 1.0, Some(true))),
        ),
        row(
            "analysed",
            Some(res(2.0, 100_000_000, 0.020, 1.0, Some(true))),
        ),
        row(
            "analysis_failed",
            Some(res(3.0, 200_000_000, 0.025, 0.9, Some(false))),
        ),
        row(
            "analysed",
            Some(res(5.0, 400_000_000, 0.040, 1.1, Some(true))),
        ),
        // Cut short: its cost is not the run's.
        row("crashed", Some(res(0.1, 1_000, 0.001, 50.0, None))),
        // Measured nothing: does not count as zero.
        row("analysed", None),
    ];
    let refs: Vec<&RunRow> = rows.iter().collect();
    let (cost, paced_n) = summarise(&refs);
    let s = |k: &str| cost.get(k).map(|s| (s.n, s.median, s.min, s.max));
    assert_eq!(s("cpu_s"), Some((4, 3.5, 2.0, 5.0)));
    assert_eq!(
        s("peak_memory_bytes"),
        Some((4, 250_000_000.0, 100_000_000.0, 400_000_000.0))
    );
    assert_eq!(s("latency_median_s"), Some((4, 0.0275, 0.020, 0.040)));
    assert_eq!(s("latency_p95_s"), Some((4, 0.055, 0.040, 0.080)));
    assert_eq!(s("real_time_factor"), Some((4, 1.0, 0.9, 1.1)));
    assert_eq!(paced_n, 3);
    // The text: median [min–max] in the display units; RTF marked.
    let mut cell = crate::report::table::Cell {
        algorithm: "a".into(),
        rank: None,
        runs: 6,
        analysed: 4,
        states: Default::default(),
        metrics: Default::default(),
        m6_never: 0,
        run_keys: vec![],
        cost,
        paced: paced_n,
    };
    assert_eq!(cell_text(&cell, CostId::CpuS), "3.50 [2.00–5.00]");
    assert_eq!(cell_text(&cell, CostId::PeakMemoryBytes), "250 [100–400]");
    assert_eq!(cell_text(&cell, CostId::LatencyMedianS), "27.5 [20.0–40.0]");
    assert_eq!(
        cell_text(&cell, CostId::RealTimeFactor),
        "1.00× [0.900×–1.10×] (paced 3/4)"
    );
    cell.paced = 4;
    assert!(cell_text(&cell, CostId::RealTimeFactor).ends_with("(paced)"));
    cell.cost.clear();
    for id in CostId::ALL {
        assert_eq!(cell_text(&cell, id), "—", "not measured is not 0");
    }
    // A run's own values; the record's peak memory when resources are absent.
    let mut old = row("analysed", None);
    old.peak_memory_bytes = Some(5_000_000);
    assert_eq!(run_text(&old, CostId::PeakMemoryBytes), "5.00");
    assert_eq!(run_text(&old, CostId::CpuS), "—");
    assert_eq!(run_text(&rows[0], CostId::RealTimeFactor), "1.00× (paced)");
    assert_eq!(run_text(&rows[2], CostId::RealTimeFactor), "0.900×");
}
