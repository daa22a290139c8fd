//! Recording readers: ROS 1 bag, MCAP, ROS 2 .db3 (the first byte picks the
//! container, the rest is the file), and the ROS 1 / CDR message decoder.
#![no_main]
use std::path::PathBuf;
use std::sync::OnceLock;

use libfuzzer_sys::fuzz_target;
use posetools::io::bag::{self, Selection};
use posetools::io::bag::rosmsg::{self, Encoding, MsgType};
use posetools::io::{self, Format};

fn dir() -> &'static PathBuf {
    static D: OnceLock<PathBuf> = OnceLock::new();
    D.get_or_init(|| {
        let d = std::env::temp_dir().join(format!("evalctl-fuzz-recording-{}", std::process::id()));
        std::fs::create_dir_all(&d).expect("temp dir");
        d
    })
}

fuzz_target!(|data: &[u8]| {
    let Some((&sel, body)) = data.split_first() else {
        return;
    };
    let (name, format) = match sel % 3 {
        0 => ("f.bag", Format::Bag),
        1 => ("f.mcap", Format::Mcap),
        _ => ("f.db3", Format::Bag2),
    };
    let p = dir().join(name);
    std::fs::write(&p, body).expect("write");
    let _ = bag::detect(&p);
    let _ = bag::topics(&p, format);
    for (topic, tf) in [("/gt", None), ("/tf", Some(("world", "base_link")))] {
        let s = Selection {
            topic: Some(topic.into()),
            tf: tf.map(|(a, b): (&str, &str)| (a.into(), b.into())),
            record_time: sel & 4 != 0,
        };
        let _ = io::read_with(&p, Some(format), &s);
    }
    for ty in [
        MsgType::PoseStamped,
        MsgType::PoseWithCovarianceStamped,
        MsgType::TransformStamped,
        MsgType::Odometry,
        MsgType::TfMessage,
    ] {
        for enc in [Encoding::Ros1, Encoding::Cdr] {
            let _ = rosmsg::decode(ty, enc, body);
        }
    }
});
