//! One function per subcommand: load the case, call `dispatch`, print the result.

use std::path::Path;

use anyhow::Context;
use octograin::case::{self, Case};
use octograin::parallel::Comm;

use super::args::{Cli, Command};
use super::dispatch::{self, RunRequest, BENCHES};
use super::output::{BadInput, Report};

/// Carry out the command line `cli`.
pub fn execute(comm: &Comm, cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Command::Run {
            case,
            out,
            restart,
            json,
            no_progress,
        } => {
            let spec = load(&case)?;
            if let Some(r) = &restart {
                if !r.is_file() {
                    return Err(BadInput(format!(
                        "--restart {}: no such checkpoint file",
                        r.display()
                    ))
                    .into());
                }
            }
            let req = RunRequest {
                out_dir: out,
                restart,
                progress: !no_progress,
                case_path: case.clone(),
            };
            dispatch::run_case(comm, &spec, req)
                .with_context(|| format!("running {}", case.display()))?
                .print(comm, json)
        }
        Command::Check { case, json } => check(comm, &case, json),
        Command::Bench {
            name,
            json,
            quick,
            case,
        } => {
            if !BENCHES.contains(&name.as_str()) {
                return Err(BadInput(format!(
                    "unknown benchmark '{name}': allowed {}",
                    BENCHES.join(", ")
                ))
                .into());
            }
            dispatch::bench(comm, &name, quick, json, case.as_deref())
                .with_context(|| format!("benchmark {name}"))
        }
        Command::Validate {
            name,
            json,
            quick,
            list,
            list_records,
            adopt_records,
            rerun_stale,
            out,
            checkpoint,
            checkpoint_minutes,
            checkpoint_steps,
            stop_after_steps,
            from,
        } => {
            if let Some(dir) = adopt_records {
                return adopt(comm, &dir, json);
            }
            if list_records {
                let dir = checkpoint.unwrap_or_else(|| "runs/ckpt".into());
                return records(comm, &dir, json);
            }
            let ck = match checkpoint {
                Some(dir) => Some(octograin::studies::dlmfd::session::Checkpointing {
                    dir,
                    minutes: checkpoint_minutes,
                    steps: checkpoint_steps,
                    stop_after: stop_after_steps,
                    from,
                    rerun_stale,
                }),
                None if checkpoint_steps > 0
                    || stop_after_steps > 0
                    || from.is_some()
                    || rerun_stale =>
                {
                    return Err(BadInput(
                        "--checkpoint-steps, --stop-after-steps, --from and --rerun-stale need --checkpoint DIR"
                            .into(),
                    )
                    .into())
                }
                None => None,
            };
            validate(comm, name, json, quick, list, out.as_deref(), ck.as_ref())
        }
        Command::Calibrate {
            case,
            out,
            checkpoint,
            checkpoint_minutes,
            stop_after_steps,
            rerun_stale,
            json,
        } => {
            if checkpoint.is_none() && stop_after_steps > 0 {
                return Err(BadInput("--stop-after-steps needs --checkpoint DIR".into()).into());
            }
            if checkpoint.is_none() && rerun_stale {
                return Err(BadInput("--rerun-stale needs --checkpoint DIR".into()).into());
            }
            let plan = checkpoint.map(|dir| octograin::studies::dlmfd::session::Checkpointing {
                dir,
                minutes: checkpoint_minutes,
                steps: 0,
                stop_after: stop_after_steps,
                from: None,
                rerun_stale,
            });
            if let Some(p) = &plan {
                p.check()?;
            }
            let r = octograin::studies::calibrate::run(comm, &case, &out, plan.as_ref())?;
            let mut text = format!(
                "{}: {} samples from {} arrays\n",
                r.case,
                r.samples,
                r.runs.len()
            );
            text += &format!(
                "table {}\nplots {}, {}\n\n{}",
                r.table.display(),
                r.histograms.display(),
                r.autocorrelations.display(),
                r.text
            );
            Report {
                text,
                json: serde_json::to_value(&r)?,
            }
            .print(comm, json)
        }
        Command::Keys => {
            if comm.is_root() {
                print!("{}", case::keys::markdown_table());
            }
            Ok(())
        }
    }
}

/// A `CaseError` already names the file, line and key: no context to add.
fn load(path: &Path) -> anyhow::Result<Case> {
    Ok(octograin::setup::load(path)?)
}

fn check(comm: &Comm, path: &Path, json: bool) -> anyhow::Result<()> {
    let spec = load(path)?;
    let mesh = dispatch::mesh_summary(&spec)
        .with_context(|| format!("{}: building the starting mesh", path.display()))?;
    let text = format!(
        "{}: ok (case file version {})\n{}",
        path.display(),
        spec.version,
        mesh.text
    );
    let json_doc =
        serde_json::json!({ "file": path.display().to_string(), "case": spec, "mesh": mesh.json });
    Report {
        text,
        json: json_doc,
    }
    .print(comm, json)
}

/// `validate --list-records`: every record in `dir`, one a line (or a JSON array).
fn records(comm: &Comm, dir: &Path, json: bool) -> anyhow::Result<()> {
    let entries = dispatch::records(dir)?;
    let now = octograin::studies::provenance::Provenance::current();
    let mut text = format!(
        "{} record(s) in {} (this build: commit {}, solver {})\n",
        entries.len(),
        dir.display(),
        now.commit,
        now.solver_hash
    );
    for e in &entries {
        text.push_str(&format!("{e}\n"));
    }
    let json_doc = serde_json::json!({
        "dir": dir.display().to_string(),
        "build": now,
        "records": entries,
    });
    Report {
        text,
        json: json_doc,
    }
    .print(comm, json)
}

/// `validate --adopt-records DIR`: each record of DIR, adopted or kept.
fn adopt(comm: &Comm, dir: &Path, json: bool) -> anyhow::Result<()> {
    let done = if comm.is_root() {
        dispatch::adopt_records(dir)?
    } else {
        Vec::new()
    };
    let mut text = String::new();
    let mut rows = Vec::new();
    for (file, what) in &done {
        let word = match what {
            octograin::studies::dlmfd::record::Adopted::Adopted => {
                "adopted: provenance unrecorded (stale, valid)"
            }
            octograin::studies::dlmfd::record::Adopted::Kept => "kept: it has its provenance",
        };
        text.push_str(&format!("{}: {word}\n", file.display()));
        rows.push(serde_json::json!({ "file": file.display().to_string(), "done": what }));
    }
    Report {
        text,
        json: serde_json::Value::Array(rows),
    }
    .print(comm, json)
}

/// `validate NAME`: the report, and exit code 1 when a check fails.
fn validate(
    comm: &Comm,
    name: Option<String>,
    json: bool,
    quick: bool,
    list: bool,
    out: Option<&Path>,
    ck: Option<&octograin::studies::dlmfd::session::Checkpointing>,
) -> anyhow::Result<()> {
    let cases = dispatch::validation_cases();
    let name = match name {
        Some(n) if !list => n,
        _ => {
            if comm.is_root() {
                for (n, what) in cases {
                    println!("{n:<18} {what}");
                }
            }
            return if list {
                Ok(())
            } else {
                Err(BadInput("validate: name a case (see --list)".into()).into())
            };
        }
    };
    if !cases.iter().any(|(n, _)| *n == name) && !octograin::studies::dlmfd::is_case(&name) {
        return Err(BadInput(format!(
            "unknown validation case '{name}': allowed {} (a sphere-reRE-N or sphere-reRE-wide-N name may end in -wakeM, the wake at M cells per diameter; a sphere-re name may end in -faces, the MAC faces inside the sphere held rigid)",
            cases.iter().map(|c| c.0).collect::<Vec<_>>().join(", ")
        ))
        .into());
    }
    if ck.is_some() && !octograin::studies::dlmfd::checkpoints(&name) {
        return Err(BadInput(format!(
            "--checkpoint: validation '{name}' writes no checkpoints (the sphere-re…, ten-cate-…, cubic-array…, hindered-settling, fluidized-bed…, wall-approach… and pair-approach… validations do)"
        ))
        .into());
    }
    if ck.is_some_and(|c| c.from.is_some()) && !name.starts_with("sphere-re") {
        return Err(BadInput(format!(
            "--from: validation '{name}' cannot start from another run (the sphere-re… validations can)"
        ))
        .into());
    }
    let (report, pass) = dispatch::validate(comm, &name, quick, out, ck)
        .with_context(|| format!("validation {name}"))?;
    report.print(comm, json)?;
    if pass {
        Ok(())
    } else {
        anyhow::bail!("validation {name}: a check failed")
    }
}
