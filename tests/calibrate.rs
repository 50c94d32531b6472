//! The model options a calibration reaches (PIs 13/14 at t_end, the face contact, peak
//! sampling, the steady-unbalance start) and `--machine`.

use catcher::drop::run::steady_unbalance;
use catcher::drop::{simulate, RunOptions};
use catcher::machine::{load_table_with_root, Machine, Overrides};
use nalgebra::Complex;

fn case(name: &str) -> String {
    format!("{}/studies/paper/case-{name}.toml", env!("CARGO_MANIFEST_DIR"))
}

fn machine(name: &str, set: &[(&str, &str)]) -> Machine {
    let o = Overrides(set.iter().map(|(k, v)| (k.to_string(), v.to_string())).collect());
    Machine::load(case(name), &o).unwrap()
}

fn run(m: &Machine, t_end: f64, history: bool) -> catcher::drop::DropResult {
    let r = simulate(
        m,
        &RunOptions { t_end: Some(t_end), record_history: history, ..Default::default() },
    )
    .unwrap();
    assert!(r.completed(), "{:?}", r.status);
    r
}

/// PIs 13/14 are the whirl rate at t_end (the last sample of the time history, which the
/// dense output writes at t_end); the 50 ms means are their own outputs.
#[test]
fn pi_13_14_are_the_whirl_rate_at_t_end_and_the_means_are_kept() {
    let m = machine("III-3", &[]);
    let r = run(&m, 0.12, true);
    let last = r.history.last().unwrap();
    assert!((last.t_s - 0.12).abs() < 1e-9);
    let ix = &r.indices;
    assert!(
        (ix.final_whirl_top_rpm - last.whirl_top_rpm).abs()
            <= 1e-6 * last.whirl_top_rpm.abs().max(1.0)
    );
    assert!(
        (ix.final_whirl_bottom_rpm - last.whirl_bottom_rpm).abs()
            <= 1e-6 * last.whirl_bottom_rpm.abs().max(1.0)
    );
    // The means over the last 50 ms from the unwrapped contact angle: close to the mean of the
    // sampled whirl rates there (the samples are every 4e-5 s).
    let w: Vec<f64> = r.history.iter().filter(|s| s.t_s >= 0.07).map(|s| s.whirl_top_rpm).collect();
    let mean = w.iter().sum::<f64>() / w.len() as f64;
    assert!(
        (ix.mean_whirl_top_rpm - mean).abs() < 0.05 * mean.abs().max(100.0),
        "{} vs {mean}",
        ix.mean_whirl_top_rpm
    );
    assert_eq!(ix.get("mean_whirl_top_rpm"), Some(ix.mean_whirl_top_rpm));
    assert_ne!(ix.final_whirl_top_rpm, ix.mean_whirl_top_rpm);
}

/// The face: "two_body" halves K_c; Hunt-Crossley damping lowers the axial peak while the
/// energy account still closes (its dissipation is booked).
#[test]
fn face_models_two_body_compliance_and_hunt_crossley_damping() {
    let m1 = machine("I-1", &[]);
    let m2 = machine("I-1", &[("contact.face_model", "\"two_body\"")]);
    assert!((m2.face_stiffness() / m1.face_stiffness() - 0.5).abs() < 1e-12);
    let e = Machine::load(
        case("I-1"),
        &Overrides(vec![("contact.face_model".into(), "\"rigid\"".into())]),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("contact.face_model") && e.contains("rigid"), "{e}");
    let t = 0.02; // first axial contact at about 8.8 ms
    let r0 = run(&m1, t, false);
    let m3 = machine("I-1", &[("contact.face_damping_s_per_m", "5.0")]);
    let r3 = run(&m3, t, false);
    assert!(
        r3.indices.peak_axial_force_n < 0.9 * r0.indices.peak_axial_force_n,
        "{} vs {}",
        r3.indices.peak_axial_force_n,
        r0.indices.peak_axial_force_n
    );
    assert!(
        r3.energy.residual_percent.abs() < 0.5,
        "energy residual {} %",
        r3.energy.residual_percent
    );
    // The axial impulse (the weight carried) barely moves.
    assert!((r3.indices.axial_impulse_ns / r0.indices.axial_impulse_ns - 1.0).abs() < 0.05);
}

/// Peaks read at the output samples are never above the continuous ones.
#[test]
fn output_peak_sampling_never_exceeds_the_continuous_peaks() {
    let m = machine("I-2", &[]);
    let mo = machine("I-2", &[("simulation.peak_sampling", "\"output\"")]);
    let (a, b) = (run(&m, 0.05, false).indices, run(&mo, 0.05, false).indices);
    for (x, y) in [
        (a.peak_radial_force_n, b.peak_radial_force_n),
        (a.peak_axial_force_n, b.peak_axial_force_n),
        (a.max_total_power_w, b.max_total_power_w),
    ] {
        assert!(y <= x * (1.0 + 1e-9) && y > 0.3 * x, "sampled {y} vs continuous {x}");
    }
    assert!(
        b.peak_axial_force_n < a.peak_axial_force_n,
        "the ~20 us axial spike falls between samples"
    );
    // The integrals do not depend on where peaks are read.
    assert_eq!(a.radial_impulse_ns, b.radial_impulse_ns);
}

/// The steady-unbalance start: with contact out of reach and no gravity, every lateral rotor
/// DOF (shaft, flywheel, motor; translation and tilt) stays on the steady synchronous orbit
/// over 20 ms (13 revolutions): within 0.1 % of the largest amplitude of its kind (m or rad),
/// the integrator's tolerance being 1e-6 relative. The default start rings from zero instead,
/// off the orbit by about the orbit's own size.
#[test]
fn steady_unbalance_start_keeps_the_rotor_on_its_orbit() {
    let free = [
        ("rotor.gravity_m_per_s2", "0.0"),
        ("initial.lateral_velocity_x_m_per_s", "0.0"),
        ("initial.lateral_velocity_y_m_per_s", "0.0"),
        ("initial.spin_angle_deg", "30.0"),
        ("catcher_bearing.radial_clearance_m", "2.0e-3"),
        ("magnetic_bearing.radial_clearance_m", "4.0e-3"),
    ];
    let mut steady = free.to_vec();
    steady.push(("initial.state", "\"steady_unbalance\""));
    let ms = machine("III-3", &steady);
    let mr = machine("III-3", &free);
    let orbit = steady_unbalance(&ms);
    let amp = |k: usize| orbit.amplitude[k].norm();
    // The hub forces are internal: the bodies' mass-weighted orbit balances the unbalance,
    // -w^2 sum(M_b Z_b) = sum(M_b e_b w^2 e^{i (theta0 + phase_b)}) (the x components).
    let r = &ms.rotor;
    let th = 30f64.to_radians();
    let a = &orbit.amplitude;
    let mx = a[0] * r.shaft.mass_kg + a[4] * r.flywheel.mass_kg + a[8] * r.motor.mass_kg;
    let unb = |b: &catcher::machine::spec::HubbedBodySpec| {
        Complex::from_polar(
            b.mass_kg * b.unbalance_eccentricity_m,
            th + b.unbalance_phase_deg.to_radians(),
        )
    };
    let want = -(unb(&r.flywheel) + unb(&r.motor));
    assert!((mx - want).norm() < 1e-6 * want.norm(), "momentum: {mx} vs {want}");
    // The shaft tilts too: the part the translation-only start left out.
    assert!(amp(2).max(amp(3)) > 1e-7, "shaft tilt {:e}", amp(2).max(amp(3)));
    let translation = [0, 1, 4, 5, 8, 9];
    let tilt = [2, 3, 6, 7, 10, 11];
    let scale = |ks: &[usize]| ks.iter().map(|&k| amp(k)).fold(0.0, f64::max);
    let (st, sr) = (scale(&translation), scale(&tilt));
    let (mut worst_steady, mut worst_rest) = (0.0f64, 0.0f64);
    for k in 1..=4 {
        let t = 0.005 * k as f64;
        let (q, _) = orbit.at(t);
        for (m, worst) in [(&ms, &mut worst_steady), (&mr, &mut worst_rest)] {
            let y = run(m, t, false).final_state;
            for (j, &i) in catcher::drop::initial::ROTOR_LATERAL.iter().enumerate() {
                let s = if translation.contains(&j) { st } else { sr };
                *worst = worst.max((y[i] - q[j]).abs() / s);
            }
        }
    }
    assert!(worst_steady < 1e-3, "steady start off its orbit by {worst_steady:.2e}");
    assert!(worst_rest > 0.3, "at-rest start rings: off the orbit by {worst_rest:.2e}");
}

/// `--machine`: the root of a case's chain is replaced, the case's own keys stay.
#[test]
fn a_machine_root_replaces_the_base_of_the_chain() {
    let dir = std::env::temp_dir().join(format!("catcher-root-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let root = dir.join("m.toml");
    let reference = format!("{}/studies/reference-machine.toml", env!("CARGO_MANIFEST_DIR"));
    std::fs::write(
        &root,
        format!("base = \"{reference}\"\nrotor.flywheel.hub.radial_stiffness_n_per_m = 1.5e8\n"),
    )
    .unwrap();
    let t = load_table_with_root(std::path::Path::new(&case("I-5")), Some(&root)).unwrap();
    let m = Machine::from_table(t, std::path::Path::new("x")).unwrap();
    assert_eq!(m.rotor.flywheel.hub.radial_stiffness_n_per_m, 1.5e8);
    assert_eq!(m.contact.dynamic_friction, 0.3); // I-5's own key
    let t = load_table_with_root(std::path::Path::new(&case("I-5")), None).unwrap();
    let m = Machine::from_table(t, std::path::Path::new("x")).unwrap();
    assert_eq!(m.rotor.flywheel.hub.radial_stiffness_n_per_m, 2.0e7);
    let _ = std::fs::remove_dir_all(&dir);
}
