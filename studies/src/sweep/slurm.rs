//! `sweep --slurm`: the scripts that run a planned sweep on a Slurm cluster.
//!
//! - `sweep.sbatch`: a job array, one task per point (`--array=0-(N-1)`), each calling
//!   `aeolian sweep --resume DIR --point $SLURM_ARRAY_TASK_ID` (a task that is requeued or rerun
//!   continues its point from its checkpoint; a finished point is not run again);
//! - `gather.sbatch`: `aeolian sweep --resume DIR --gather`;
//! - `submit.sh`: submits the array, then the gathering job with `--dependency=afterany:<array>`,
//!   and prints both job ids. `afterany`, not `afterok`: with `afterok` one failed task would keep
//!   the gathering job pending for ever (`DependencyNeverSatisfied`); with `afterany` it runs once
//!   every task has ended and, if a point failed, names it (and exits 1) so that it can be rerun
//!   with `sbatch --array=I,J sweep.sbatch`.
//!
//! The scripts call the binary that wrote them (`std::env::current_exe`, absolute) on the
//! absolute sweep folder, so they work from any directory of a cluster that shares the file
//! system. Logs go to `DIR/slurm/`.

use std::path::Path;

use super::plan::Sweep;
use crate::{Error, Result};

/// Slurm's default `MaxArraySize` (largest array index + 1).
const DEFAULT_MAX_ARRAY: usize = 1001;

/// `text` as one word of a POSIX shell (single quotes).
fn quoted(text: &str) -> String {
    format!("'{}'", text.replace('\'', r"'\''"))
}

/// Writes `sweep.sbatch`, `gather.sbatch` and `submit.sh` into the sweep's folder for the binary
/// `exe`. Returns the path of `submit.sh`.
pub fn write(sweep: &Sweep, exe: &Path) -> Result<std::path::PathBuf> {
    let dir = sweep.dir.path();
    let dir_text = dir
        .to_str()
        .ok_or_else(|| Error::Slurm(format!("the folder {} is not UTF-8", dir.display())))?;
    if dir_text.chars().any(|c| c.is_whitespace() || c == '\'') {
        return Err(Error::Slurm(format!(
            "the folder `{dir_text}` holds a space or a quote, which #SBATCH lines cannot hold: choose another --out"
        )));
    }
    let exe = exe
        .to_str()
        .ok_or_else(|| Error::Slurm(format!("the binary's path {} is not UTF-8", exe.display())))?;
    let n = sweep.points.len();
    sweep.dir.sub("slurm")?;
    let (q_exe, q_dir) = (quoted(exe), quoted(dir_text));
    let array = format!(
        "#!/bin/bash
# The sweep planned in {dir_text}: {n} points ({what}), one array task each.
# Submit with `bash {dir_text}/submit.sh` (this array, then gather.sbatch after it), or by hand:
#   array=$(sbatch --parsable {dir_text}/sweep.sbatch)
#   sbatch --dependency=afterany:${{array%%;*}} {dir_text}/gather.sbatch
# Rerun some points only: sbatch --array=3,7 {dir_text}/sweep.sbatch
# Points are listed in points.csv (index, values, seed, folder). Edit the #SBATCH lines for your
# cluster (partition, account, time limit, memory); a task that hits its time limit and is rerun
# continues its point from its last checkpoint.
#SBATCH --job-name=aeolian-sweep
#SBATCH --array=0-{last}
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
#SBATCH --chdir={dir_text}
#SBATCH --output={dir_text}/slurm/point-%a.out
export RAYON_NUM_THREADS=\"${{SLURM_CPUS_PER_TASK:-1}}\"
exec {q_exe} --quiet sweep --resume {q_dir} --point \"$SLURM_ARRAY_TASK_ID\"
",
        what = sweep.describe(),
        last = n - 1,
    );
    let gather = format!(
        "#!/bin/bash
# Gathers the sweep planned in {dir_text} into sweep.csv, points.csv and sweep.svg once its array
# has ended; names the points that are not finished (and exits 1) if any.
#SBATCH --job-name=aeolian-gather
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
#SBATCH --chdir={dir_text}
#SBATCH --output={dir_text}/slurm/gather.out
exec {q_exe} --quiet sweep --resume {q_dir} --gather
"
    );
    let submit = format!(
        "#!/usr/bin/env bash
# Submits the sweep planned in {dir_text}: the job array (one task per point), then the gathering
# job, which starts once every task has ended (afterany: it names any point that failed).
# Arguments are passed to both sbatch calls, e.g. `bash submit.sh --partition=short --account=geo`.
set -euo pipefail
array=$(sbatch --parsable \"$@\" {q_dir}/sweep.sbatch)
array=${{array%%;*}}
gather=$(sbatch --parsable \"$@\" --dependency=afterany:\"$array\" {q_dir}/gather.sbatch)
gather=${{gather%%;*}}
echo \"array job $array: {n} tasks, one per point (logs: {dir_text}/slurm/point-<I>.out)\"
echo \"gather job $gather: after the array (log: {dir_text}/slurm/gather.out)\"
"
    );
    sweep.dir.write_bytes("sweep.sbatch", array.as_bytes())?;
    sweep.dir.write_bytes("gather.sbatch", gather.as_bytes())?;
    let path = sweep.dir.write_bytes("submit.sh", submit.as_bytes())?;
    #[cfg(unix)]
    for name in ["sweep.sbatch", "gather.sbatch", "submit.sh"] {
        use std::os::unix::fs::PermissionsExt;
        let file = sweep.dir.file(name);
        std::fs::set_permissions(&file, std::fs::Permissions::from_mode(0o755))
            .map_err(Error::io("set the permissions of", &file))?;
    }
    if n > DEFAULT_MAX_ARRAY {
        // Through the log (shown at the default level `warn`): a library does not print.
        tracing::warn!(
            "{n} array tasks: array indices must be below Slurm's MaxArraySize, {DEFAULT_MAX_ARRAY} by default (see `scontrol show config | grep MaxArraySize`)"
        );
    }
    Ok(path)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quoting_survives_quotes() {
        assert_eq!(quoted("/a/b"), "'/a/b'");
        assert_eq!(quoted("it's"), r"'it'\''s'");
    }
}
