//! The "burn" runner's program, which the local and the docker executors'
//! resource tests both run: it allocates and touches 300 MiB, burns CPU until
//! the process has used 2 CPU-seconds in all (startup included), and writes the
//! ground truth as poses with unpaced frame times of i ms for frame i. Known
//! peaks and CPU time are what those tests measure against.

/// The Python program (`python3 -S -c BURN_PY SEQ CALIB OUT PARAMS`, the
/// runner API's arguments). It holds no single quote, so a shell script can
/// quote it in single quotes.
pub const BURN_PY: &str = r##"
import sys, time, os, shutil
seq, out = sys.argv[1], sys.argv[3]
n = 300 << 20
b = bytearray(n)
for i in range(0, n, 4096):
    b[i] = 1
x = 0
while time.process_time() < 2.0:
    for _ in range(1000):
        x += 1
shutil.copy(seq + "/groundtruth.txt", out + "/poses.txt")
os.makedirs(out + "/extra", exist_ok=True)
with open(out + "/extra/frame_times.txt", "w") as f:
    f.write("# paced: no\n")
    for i, l in enumerate(l for l in open(seq + "/rgb.txt") if not l.startswith("#")):
        f.write("%s 0.%03d\n" % (l.split()[0], i + 1))
print(len(b), x > 0)
"##;

/// A runner script's body that runs [`BURN_PY`] on the runner's arguments.
pub fn burn_runner_body() -> String {
    format!("exec python3 -S -c '{BURN_PY}' \"$@\"")
}
