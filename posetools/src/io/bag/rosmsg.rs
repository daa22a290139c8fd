//! Decoding of the few ROS message types a trajectory comes in, from both
//! wire formats: ROS 1 serialisation (little-endian, packed, strings as
//! `u32 length + bytes`) and ROS 2 CDR (a 4-byte encapsulation header saying
//! little- or big-endian, every primitive aligned to its size counted from the
//! end of that header, strings as `u32 length` including a NUL).
//!
//! | type | pose taken from |
//! |---|---|
//! | `geometry_msgs/PoseStamped` | `pose` |
//! | `geometry_msgs/PoseWithCovarianceStamped` | `pose.pose` |
//! | `geometry_msgs/TransformStamped` | `transform` (`header.frame_id` → `child_frame_id`) |
//! | `nav_msgs/Odometry` | `pose.pose` |
//! | `tf2_msgs/TFMessage` | its `transforms[]` (see [`super`] for the chain) |
//!
//! A message must be consumed exactly (ROS 1) or up to the CDR padding: a
//! message of another definition under the same name is refused, never read
//! as garbage. Every length is checked against the bytes left before anything
//! is allocated.

/// The message types a track can be read from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MsgType {
    PoseStamped,
    PoseWithCovarianceStamped,
    TransformStamped,
    Odometry,
    TfMessage,
}

/// The wire format of a topic's messages.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Encoding {
    /// ROS 1 serialisation (`.bag`, MCAP `ros1`).
    Ros1,
    /// OMG CDR as ROS 2 writes it (`.db3`, MCAP `cdr`).
    Cdr,
}

impl MsgType {
    /// The type of a ROS 1 (`geometry_msgs/PoseStamped`) or ROS 2
    /// (`geometry_msgs/msg/PoseStamped`) type name; `None` when unsupported.
    pub fn from_name(name: &str) -> Option<MsgType> {
        let n = name.trim().replace("/msg/", "/");
        Some(match n.as_str() {
            "geometry_msgs/PoseStamped" => MsgType::PoseStamped,
            "geometry_msgs/PoseWithCovarianceStamped" => MsgType::PoseWithCovarianceStamped,
            "geometry_msgs/TransformStamped" => MsgType::TransformStamped,
            "nav_msgs/Odometry" => MsgType::Odometry,
            "tf2_msgs/TFMessage" | "tf/tfMessage" => MsgType::TfMessage,
            _ => return None,
        })
    }

    /// The supported type names (ROS 1 spelling), for messages.
    pub const SUPPORTED: &'static str = "geometry_msgs/PoseStamped, \
        geometry_msgs/PoseWithCovarianceStamped, geometry_msgs/TransformStamped, \
        nav_msgs/Odometry, tf2_msgs/TFMessage (with --tf PARENT:CHILD)";
}

/// One stamped pose or transform as a message carries it.
#[derive(Debug, Clone, PartialEq)]
pub struct StampedPose {
    /// Header stamp: seconds (ROS 1: unsigned, ROS 2: signed) and nanoseconds.
    pub sec: i64,
    pub nsec: u32,
    pub frame_id: String,
    /// The child frame (TransformStamped, Odometry; empty otherwise).
    pub child_frame_id: String,
    pub translation: [f64; 3],
    /// `x y z w`.
    pub rotation: [f64; 4],
}

impl StampedPose {
    /// The header stamp in seconds, as evo computes it (`sec + nanosec * 1e-9`).
    pub fn stamp(&self) -> f64 {
        self.sec as f64 + self.nsec as f64 * 1e-9
    }
}

/// A decoded message: one pose, or the transforms of a TFMessage.
#[derive(Debug, Clone, PartialEq)]
pub enum Decoded {
    Pose(StampedPose),
    Transforms(Vec<StampedPose>),
}

/// Decode one message of type `ty` in `encoding`.
pub fn decode(ty: MsgType, encoding: Encoding, data: &[u8]) -> Result<Decoded, String> {
    let mut c = match encoding {
        Encoding::Ros1 => Cursor::ros1(data),
        Encoding::Cdr => Cursor::cdr(data)?,
    };
    let d = match ty {
        MsgType::PoseStamped => {
            let (sec, nsec, frame_id) = c.header()?;
            let (translation, rotation) = c.pose()?;
            Decoded::Pose(StampedPose {
                sec,
                nsec,
                frame_id,
                child_frame_id: String::new(),
                translation,
                rotation,
            })
        }
        MsgType::PoseWithCovarianceStamped => {
            let (sec, nsec, frame_id) = c.header()?;
            let (translation, rotation) = c.pose()?;
            c.skip_f64s(36)?;
            Decoded::Pose(StampedPose {
                sec,
                nsec,
                frame_id,
                child_frame_id: String::new(),
                translation,
                rotation,
            })
        }
        MsgType::TransformStamped => Decoded::Pose(c.transform_stamped()?),
        MsgType::Odometry => {
            let (sec, nsec, frame_id) = c.header()?;
            let child_frame_id = c.string()?;
            let (translation, rotation) = c.pose()?;
            c.skip_f64s(36)?; // pose covariance
            c.skip_f64s(6 + 36)?; // twist + covariance
            Decoded::Pose(StampedPose {
                sec,
                nsec,
                frame_id,
                child_frame_id,
                translation,
                rotation,
            })
        }
        MsgType::TfMessage => {
            let n = c.u32()? as usize;
            // Each TransformStamped takes at least 7 f64 + stamp + 2 string lengths.
            if n > c.remaining() / (7 * 8 + 16) {
                return Err(format!(
                    "TFMessage says {n} transforms, more than its {} bytes can hold",
                    c.remaining()
                ));
            }
            let mut v = Vec::with_capacity(n);
            for _ in 0..n {
                v.push(c.transform_stamped()?);
            }
            Decoded::Transforms(v)
        }
    };
    c.finish()?;
    Ok(d)
}

/// A bounds-checked reader over one message.
struct Cursor<'a> {
    data: &'a [u8],
    pos: usize,
    /// Start of the aligned payload (CDR: after the 4-byte header); `None` for ROS 1 (packed).
    align_base: Option<usize>,
    big_endian: bool,
}

impl<'a> Cursor<'a> {
    fn ros1(data: &'a [u8]) -> Self {
        Cursor {
            data,
            pos: 0,
            align_base: None,
            big_endian: false,
        }
    }

    fn cdr(data: &'a [u8]) -> Result<Self, String> {
        if data.len() < 4 {
            return Err(format!(
                "{} bytes: too short for the CDR encapsulation header",
                data.len()
            ));
        }
        let big_endian = match (data[0], data[1]) {
            (0, 0) | (0, 2) => true,
            (0, 1) | (0, 3) => false,
            (a, b) => {
                return Err(format!(
                    "CDR encapsulation {a:#04x} {b:#04x} is not plain CDR (big- or little-endian)"
                ))
            }
        };
        Ok(Cursor {
            data,
            pos: 4,
            align_base: Some(4),
            big_endian,
        })
    }

    fn remaining(&self) -> usize {
        self.data.len() - self.pos
    }

    fn align(&mut self, n: usize) -> Result<(), String> {
        if let Some(base) = self.align_base {
            let off = (self.pos - base) % n;
            if off != 0 {
                self.take(n - off)?;
            }
        }
        Ok(())
    }

    fn take(&mut self, n: usize) -> Result<&'a [u8], String> {
        if n > self.remaining() {
            return Err(format!(
                "the message ends after {} bytes, inside a field at byte {} that needs {n}",
                self.data.len(),
                self.pos
            ));
        }
        let s = &self.data[self.pos..self.pos + n];
        self.pos += n;
        Ok(s)
    }

    fn u32(&mut self) -> Result<u32, String> {
        self.align(4)?;
        let b: [u8; 4] = self.take(4)?.try_into().expect("4 bytes");
        Ok(if self.big_endian {
            u32::from_be_bytes(b)
        } else {
            u32::from_le_bytes(b)
        })
    }

    fn f64(&mut self) -> Result<f64, String> {
        self.align(8)?;
        let b: [u8; 8] = self.take(8)?.try_into().expect("8 bytes");
        Ok(if self.big_endian {
            f64::from_be_bytes(b)
        } else {
            f64::from_le_bytes(b)
        })
    }

    fn skip_f64s(&mut self, n: usize) -> Result<(), String> {
        for _ in 0..n {
            self.f64()?;
        }
        Ok(())
    }

    fn string(&mut self) -> Result<String, String> {
        let n = self.u32()? as usize;
        let bytes = self.take(n)?;
        let bytes = match self.align_base {
            // CDR counts the terminating NUL.
            Some(_) => match bytes.split_last() {
                Some((0, s)) => s,
                Some(_) => return Err("a CDR string without its terminating NUL".into()),
                None => bytes,
            },
            None => bytes,
        };
        String::from_utf8(bytes.to_vec()).map_err(|_| "a frame id that is not UTF-8".to_string())
    }

    /// `std_msgs/Header`: ROS 1 `seq, stamp, frame_id`; ROS 2 `stamp, frame_id`.
    fn header(&mut self) -> Result<(i64, u32, String), String> {
        let (sec, nsec) = match self.align_base {
            None => {
                let _seq = self.u32()?;
                (self.u32()? as i64, self.u32()?)
            }
            Some(_) => (self.u32()? as i32 as i64, self.u32()?),
        };
        if nsec >= 1_000_000_000 {
            return Err(format!("header stamp nanoseconds {nsec} are not below 1e9"));
        }
        Ok((sec, nsec, self.string()?))
    }

    /// `geometry_msgs/Pose` (`Point` + `Quaternion`) or `Transform`
    /// (`Vector3` + `Quaternion`): the same seven doubles.
    fn pose(&mut self) -> Result<([f64; 3], [f64; 4]), String> {
        let mut v = [0.0; 7];
        for x in v.iter_mut() {
            *x = self.f64()?;
        }
        if let Some(i) = v.iter().position(|x| !x.is_finite()) {
            return Err(format!("pose value {i} is {} (not finite)", v[i]));
        }
        Ok(([v[0], v[1], v[2]], [v[3], v[4], v[5], v[6]]))
    }

    fn transform_stamped(&mut self) -> Result<StampedPose, String> {
        let (sec, nsec, frame_id) = self.header()?;
        let child_frame_id = self.string()?;
        let (translation, rotation) = self.pose()?;
        Ok(StampedPose {
            sec,
            nsec,
            frame_id,
            child_frame_id,
            translation,
            rotation,
        })
    }

    /// ROS 1 messages are consumed exactly; CDR may end in alignment padding.
    fn finish(&self) -> Result<(), String> {
        let left = self.remaining();
        let allowed = if self.align_base.is_some() { 3 } else { 0 };
        if left > allowed {
            return Err(format!(
                "{left} bytes left after the message: it is not the standard definition of its type"
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// A writer of both wire formats, for tests (and fuzz seeds).
    pub(crate) struct Writer {
        pub buf: Vec<u8>,
        cdr: bool,
    }

    impl Writer {
        pub fn new(encoding: Encoding) -> Self {
            match encoding {
                Encoding::Ros1 => Writer {
                    buf: Vec::new(),
                    cdr: false,
                },
                Encoding::Cdr => Writer {
                    buf: vec![0, 1, 0, 0],
                    cdr: true,
                },
            }
        }
        fn align(&mut self, n: usize) {
            if self.cdr {
                while !(self.buf.len() - 4).is_multiple_of(n) {
                    self.buf.push(0);
                }
            }
        }
        pub fn u32(&mut self, v: u32) {
            self.align(4);
            self.buf.extend_from_slice(&v.to_le_bytes());
        }
        pub fn f64(&mut self, v: f64) {
            self.align(8);
            self.buf.extend_from_slice(&v.to_le_bytes());
        }
        pub fn string(&mut self, s: &str) {
            if self.cdr {
                self.u32(s.len() as u32 + 1);
                self.buf.extend_from_slice(s.as_bytes());
                self.buf.push(0);
            } else {
                self.u32(s.len() as u32);
                self.buf.extend_from_slice(s.as_bytes());
            }
        }
        pub fn header(&mut self, sec: u32, nsec: u32, frame: &str) {
            if !self.cdr {
                self.u32(7);
            }
            self.u32(sec);
            self.u32(nsec);
            self.string(frame);
        }
        pub fn pose(&mut self, p: [f64; 3], q: [f64; 4]) {
            for v in p.iter().chain(q.iter()) {
                self.f64(*v);
            }
        }
        pub fn transform(
            &mut self,
            sec: u32,
            nsec: u32,
            parent: &str,
            child: &str,
            p: [f64; 3],
            q: [f64; 4],
        ) {
            self.header(sec, nsec, parent);
            self.string(child);
            self.pose(p, q);
        }
    }

    #[test]
    fn names_of_both_generations() {
        assert_eq!(
            MsgType::from_name("geometry_msgs/msg/PoseStamped"),
            Some(MsgType::PoseStamped)
        );
        assert_eq!(
            MsgType::from_name("nav_msgs/Odometry"),
            Some(MsgType::Odometry)
        );
        assert_eq!(
            MsgType::from_name("tf2_msgs/msg/TFMessage"),
            Some(MsgType::TfMessage)
        );
        assert_eq!(MsgType::from_name("sensor_msgs/Image"), None);
    }

    #[test]
    fn pose_stamped_in_both_encodings_and_truncations_refused() {
        for enc in [Encoding::Ros1, Encoding::Cdr] {
            let mut w = Writer::new(enc);
            w.header(1305031102, 175304000, "world");
            w.pose([1.0, -2.0, 3.5], [0.0, 0.0, 0.6, 0.8]);
            let d = decode(MsgType::PoseStamped, enc, &w.buf).expect("decodes");
            let Decoded::Pose(p) = d else { panic!("pose") };
            assert_eq!(p.frame_id, "world");
            assert_eq!(p.translation, [1.0, -2.0, 3.5]);
            assert_eq!(p.rotation, [0.0, 0.0, 0.6, 0.8]);
            assert_eq!(p.stamp(), 1305031102.175304);
            for cut in 0..w.buf.len() {
                let e = decode(MsgType::PoseStamped, enc, &w.buf[..cut]);
                assert!(e.is_err(), "{enc:?} cut at {cut} accepted");
            }
            // A longer message (another definition) is refused.
            let mut longer = w.buf.clone();
            longer.extend_from_slice(&[0u8; 8]);
            let e = decode(MsgType::PoseStamped, enc, &longer).expect_err("longer");
            assert!(e.contains("not the standard definition"), "{e}");
        }
    }

    #[test]
    fn odometry_and_tf_message() {
        for enc in [Encoding::Ros1, Encoding::Cdr] {
            let mut w = Writer::new(enc);
            w.header(5, 6, "odom");
            w.string("base_link");
            w.pose([1.0, 2.0, 3.0], [0.0, 0.0, 0.0, 1.0]);
            for _ in 0..(36 + 6 + 36) {
                w.f64(0.5);
            }
            let Decoded::Pose(p) = decode(MsgType::Odometry, enc, &w.buf).expect("odom") else {
                panic!("pose")
            };
            assert_eq!(p.child_frame_id, "base_link");
            assert_eq!(p.translation, [1.0, 2.0, 3.0]);

            let mut w = Writer::new(enc);
            w.u32(2);
            w.transform(1, 0, "world", "odom", [1.0, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0]);
            w.transform(1, 5, "odom", "base", [0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]);
            let Decoded::Transforms(v) = decode(MsgType::TfMessage, enc, &w.buf).expect("tf")
            else {
                panic!("tf")
            };
            assert_eq!(v.len(), 2);
            assert_eq!(v[1].child_frame_id, "base");
            // A hostile count is refused before allocating.
            let mut w = Writer::new(enc);
            w.u32(u32::MAX);
            let e = decode(MsgType::TfMessage, enc, &w.buf).expect_err("count");
            assert!(e.contains("more than its"), "{e}");
        }
    }
}
