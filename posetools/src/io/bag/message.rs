//! What a container reader (ROS 1 bag, ROS 2 bag, MCAP) hands to the
//! dispatch above it: the topics it found and each message of a wanted topic,
//! undecoded. The readers know nothing of poses; the dispatch decodes.

use super::rosmsg::Encoding;

/// A topic of a recording.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TopicInfo {
    pub name: String,
    /// The type name as the recording spells it.
    pub msg_type: String,
    /// The wire format, `None` when it is neither ROS 1 nor CDR (e.g. MCAP `json`).
    pub encoding: Option<Encoding>,
    /// Messages seen (for MCAP and ROS 1: those read, i.e. all of them).
    pub count: u64,
}

/// One message handed from a container reader to [`super::read`].
pub(crate) struct RawMessage<'a> {
    /// Index into the wanted topics.
    pub want: usize,
    /// Recorder time, nanoseconds.
    pub time_ns: u64,
    pub data: &'a [u8],
    /// Where it is, for messages (`byte 1234`, `row 17`).
    pub at: String,
}

/// The callback a container reader calls for each message of a wanted topic.
pub(crate) type OnMessage<'a> = dyn FnMut(&TopicInfo, RawMessage<'_>) -> Result<(), String> + 'a;
