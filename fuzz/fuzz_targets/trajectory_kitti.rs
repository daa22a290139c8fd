//! KITTI trajectory reader, with and without a times file (the input's first
//! line, when it holds one number per row after a `---` separator line).
#![no_main]
use libfuzzer_sys::fuzz_target;
use posetools::io::{self, kitti, Format};

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let (poses, times) = match text.split_once("\n---\n") {
        Some((p, t)) => (p, Some(t)),
        None => (&*text, None),
    };
    let _ = io::detect(poses);
    let _ = io::parse(poses, "fuzz.txt", Format::Kitti);
    if let Some(t) = times {
        let stamps: Vec<f64> = t
            .lines()
            .filter_map(|l| l.trim().parse().ok())
            .collect();
        if let Ok(l) = kitti::parse(poses, "fuzz.txt", Some(&stamps)) {
            let _ = kitti::to_string(&l.track);
            let _ = kitti::times_to_string(&l.track);
        }
    }
});
