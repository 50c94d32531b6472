use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;

use catcher::bearing::table::{
    bearing_table, format_table, DEFAULT_PRELOADS_N, DEFAULT_SPEEDS_RPM,
};
use catcher::report;

#[derive(Args, Debug)]
pub struct BearingArgs {
    /// Machine or case file (TOML).
    machine: PathBuf,
    /// Inner race speeds, rpm, comma separated (default 0..40000 step 5000).
    #[arg(long, value_delimiter = ',')]
    speeds: Option<Vec<f64>>,
    /// Axial preloads, N, comma separated (default 88.96, 222.41, 355.86).
    #[arg(long, value_delimiter = ',')]
    preloads: Option<Vec<f64>>,
    /// Print one JSON array (one object per speed and preload) instead of the table.
    #[arg(long)]
    json: bool,
    /// Folder for the CSV and SVG (default reports/bearing/).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Override machine keys, e.g. --set catcher_bearing.free_contact_angle_deg=20.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
}

pub fn run(a: BearingArgs) -> Result<ExitCode, String> {
    let m = super::load_machine(&a.machine, &a.set)?;
    let speeds = a.speeds.unwrap_or_else(|| DEFAULT_SPEEDS_RPM.to_vec());
    let preloads = a.preloads.unwrap_or_else(|| DEFAULT_PRELOADS_N.to_vec());
    for (what, v) in [("--speeds", &speeds), ("--preloads", &preloads)] {
        if v.is_empty() || v.iter().any(|x| !x.is_finite() || *x < 0.0) {
            return Err(format!("{what} {v:?}: give non-negative finite numbers"));
        }
    }
    if preloads.contains(&0.0) {
        return Err(
            "--preloads: a preload of 0 N leaves the rows unloaded; give positive values".into()
        );
    }
    let rows = bearing_table(&m.ball_bearing(), &speeds, &preloads).map_err(|e| e.to_string())?;
    if a.json {
        super::print_json(&rows)?;
        return Ok(ExitCode::SUCCESS);
    }
    println!(
        "catcher bearing of {} ({} rows, {} balls per row)",
        m.name, m.catcher_bearing.rows, m.catcher_bearing.ball_count
    );
    print!("{}", format_table(&rows));
    let dir = a.out.unwrap_or_else(|| PathBuf::from("reports/bearing"));
    std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let (csv, svg) = (dir.join("stiffness.csv"), dir.join("stiffness.svg"));
    report::bearing::write_csv(&rows, &csv).map_err(|e| format!("{}: {e}", csv.display()))?;
    report::bearing::write_svg(&rows, &svg).map_err(|e| format!("{}: {e}", svg.display()))?;
    println!("wrote {} and {}", csv.display(), svg.display());
    Ok(ExitCode::SUCCESS)
}
