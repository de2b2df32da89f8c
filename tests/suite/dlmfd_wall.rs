//! A sphere driven towards a no-slip wall in Stokes flow (`validate
//! wall-approach`, src/studies/dlmfd/wall_approach.rs): λ = F/(6π μ a U) at the
//! gap δ/a = 1 against Brenner's (1961) exact series, λ_B(1) = 2.1255.
//!
//! The run is the study's `--quick` sweep: 8 cells per diameter, the sphere
//! started at δ/a = 1.2 in fluid at rest and passing δ/a = 1 after 0.2 a of
//! travel (4 a²/ν), 129 steps (10.6 s of CPU). The tolerance (8 %) is set from
//! the study's own measurements at 8 cells/D (docs/validations.md): the quick
//! sweep gives λ 6.7 % low at δ/a = 1, the full sweep (from δ/a = 1.6, 12 a²/ν
//! of travel before it) 7.1 % low — the mesh's error on the drag of a sphere at
//! 8 cells per diameter, of the size of the cubic array's −7.9 % at 7.9 cells/d
//! (the no-slip surface of the trilinear stencils, `dlmfd` lib docs), the gap
//! refinement not yet acting (δ = 4 surface cells). The sign is checked too:
//! the coarse sphere drags too little.
//!
//! The same sweep stopped after 60 steps with a checkpoint (`--checkpoint`,
//! `--stop-after-steps`) and resumed gives the straight sweep's λ bit for bit
//! (reference: exact, a resume continues the same arithmetic), and once its
//! checkpoint is gone its record reports it.

#[test]
fn the_sphere_approaching_a_wall_meets_brenners_resistance_at_one_radius() {
    let (lambda, brenner) =
        crate::common::quick_figure("wall-approach", "lambda = F / (6 pi mu a U)", "delta/a 1");
    // Brenner 1961 at h/a = 2, from the series (its unit test checks it against
    // Brenner's table)
    assert!((brenner - 2.1255).abs() < 1e-4, "{brenner}");
    let err = (lambda - brenner) / brenner;
    assert!(
        err < 0.0 && err > -0.08,
        "lambda {lambda} against {brenner}: {err}"
    );

    let dir = crate::common::scratch("dlmfd_wall", "resume");
    let run = |extra: &[&str]| {
        std::process::Command::new(env!("CARGO_BIN_EXE_octograin"))
            .args([
                "validate",
                "wall-approach",
                "--quick",
                "--json",
                "--checkpoint",
            ])
            .arg(&dir)
            .args(extra)
            .env("RAYON_NUM_THREADS", "1")
            .output()
            .expect("the octograin binary runs")
    };
    let lambda_of = |out: &std::process::Output| -> (f64, bool) {
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let f = crate::common::figure_in(&out.stdout, "lambda = F / (6 pi mu a U)", "delta/a 1");
        (f["value"].as_f64().unwrap(), f["from_record"].is_object())
    };
    let stopped = run(&["--stop-after-steps", "60"]);
    let why = String::from_utf8_lossy(&stopped.stderr);
    assert!(
        !stopped.status.success() && why.contains("stopped at step 60"),
        "{why}"
    );
    let (resumed, _) = lambda_of(&run(&[]));
    assert_eq!(
        resumed.to_bits(),
        lambda.to_bits(),
        "{resumed} against {lambda}"
    );
    for entry in std::fs::read_dir(&dir).unwrap().flatten() {
        if entry.path().to_string_lossy().ends_with(".ckpt.h5") {
            std::fs::remove_file(entry.path()).unwrap();
        }
    }
    let (reported, from_record) = lambda_of(&run(&[]));
    assert!(
        from_record && reported.to_bits() == lambda.to_bits(),
        "{reported}"
    );
}
