//! The PNGs of a calibration: written (a PNG signature), atomically (no
//! NAME.tmp.png left behind), and an error, not a panic, for a directory that
//! does not exist. Skipped with a notice when no sans-serif font is installed
//! (`scripts/setup.sh` installs DejaVu).

mod common;

use common::Ou;
use octograin_calibrate::{fit, plots, Bins, Error, Fit, Params};
use plotters::style::{FontDesc, FontFamily, FontStyle};
use std::path::Path;

fn font() -> bool {
    FontDesc::new(FontFamily::SansSerif, 12.0, FontStyle::Normal)
        .box_size("x")
        .is_ok()
}

#[test]
fn plots_are_written_whole_or_not_at_all() {
    if !font() {
        println!(
            "NOTICE: skipping the calibration plots: no sans-serif font (run scripts/setup.sh)"
        );
        return;
    }
    let ou = |run, re, t| Ou {
        run,
        re,
        eps: 0.5,
        m: 1.0,
        sigma: 0.2,
        t,
        dt: 0.05,
        series: 10,
        len: 300,
    };
    let mut s = ou(0, 5.0, 0.2).samples(1);
    s.extend(ou(1, 50.0, 0.4).samples(2));
    s.extend(common::constant(2, 5, 30, 0.05, 500.0, 0.5));
    let bins = Bins::new(&[1.0, 10.0, 100.0, 1000.0], &[0.4, 0.6]).unwrap();
    let p = Params {
        replicates: 10,
        ..Params::default()
    };
    let f = fit(&s, &bins, &p).unwrap();
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("calibrate_plots");
    std::fs::create_dir_all(&dir).unwrap();
    type Write = fn(&Path, &Fit) -> Result<(), Error>;
    let figures: [(&str, Write); 2] = [
        ("histograms", plots::histograms),
        ("autocorrelations", plots::autocorrelations),
    ];
    for (name, write) in figures {
        let path = dir.join(format!("{name}.png"));
        write(&path, &f).unwrap();
        let png = std::fs::read(&path).unwrap();
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n", "{name}: a PNG file");
        assert!(
            !dir.join(format!("{name}.tmp.png")).exists(),
            "{name}: tmp left"
        );
        let missing = dir.join("no/such/dir").join(format!("{name}.png"));
        let e = write(&missing, &f).unwrap_err().to_string();
        assert!(e.contains("no/such/dir"), "{e}");
    }
}
