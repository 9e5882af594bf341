//! Robot bags: ROS 2 MCAP ([`mcap`]) and SQLite ([`db3`]) files and folders,
//! ROS 1 `.bag` files ([`rosbag1`]); the messages gridlore uses decoded from
//! CDR or the ROS 1 serialisation ([`messages`]); the TF tree ([`tf`]); and an
//! MCAP writer of derived maps ([`mod@write`]), with their masses as Foxglove grids ([`foxglove`]).
//!
//! A container is told by its first bytes, not its name. Every length and
//! offset read from a file is checked: a truncated or corrupt bag is a
//! [`BagError`] naming the byte offset, never a panic.

pub mod cdr;
pub mod db3;
pub mod foxglove;
pub mod grids;
pub mod mcap;
pub mod messages;
pub mod ros1;
pub mod rosbag1;
pub mod tf;
pub mod wire;
pub mod write;

use std::collections::HashMap;
use std::io::Read;
use std::path::{Path, PathBuf};
pub use wire::WireError;

/// The containers gridlore reads.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Container {
    /// ROS 2's default storage since Iron.
    Mcap,
    /// ROS 2's SQLite storage (`.db3`).
    Sqlite,
    /// ROS 1 bag format 2.0.
    Ros1,
}

impl Container {
    /// How people call it.
    pub fn name(self) -> &'static str {
        match self {
            Container::Mcap => "MCAP file",
            Container::Sqlite => "ROS 2 SQLite bag",
            Container::Ros1 => "ROS 1 bag",
        }
    }

    /// The container whose magic bytes start `head`.
    pub fn sniff(head: &[u8]) -> Option<Container> {
        if head.starts_with(b"\x89MCAP0\r\n") {
            Some(Container::Mcap)
        } else if head.starts_with(b"SQLite format 3\0") {
            Some(Container::Sqlite)
        } else if head.starts_with(b"#ROSBAG V2.0\n") {
            Some(Container::Ros1)
        } else {
            None
        }
    }
}

/// How a topic's messages are serialised.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Encoding {
    /// ROS 2.
    Cdr,
    /// ROS 1.
    Ros1,
}

/// One topic of a bag and what was seen of it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Topic {
    /// `/scan`.
    pub name: String,
    /// As the bag names it: `sensor_msgs/msg/LaserScan` (ROS 2) or `sensor_msgs/LaserScan` (ROS 1).
    pub type_name: String,
    /// The serialisation, or `None` for one gridlore does not decode (JSON, protobuf).
    pub encoding: Option<Encoding>,
    /// Messages.
    pub count: u64,
    /// The first and last message's log time (ns), `None` before the first.
    pub span: Option<(i64, i64)>,
}

impl Topic {
    /// Whether the type is `package/Name` in either spelling (`nav_msgs/OccupancyGrid` or `nav_msgs/msg/OccupancyGrid`).
    pub fn is(&self, package: &str, name: &str) -> bool {
        let t = self.type_name.as_str();
        t.strip_prefix(package)
            .and_then(|rest| rest.strip_prefix('/'))
            .map(|rest| rest.strip_prefix("msg/").unwrap_or(rest))
            .is_some_and(|rest| rest == name)
    }
}

/// One message as stored.
#[derive(Clone, Copy, Debug)]
pub struct Message<'a> {
    /// The message's log (receive) time, ns.
    pub time: i64,
    /// Its serialised bytes.
    pub data: &'a [u8],
    /// Where in the file it is, for errors.
    pub at: Location,
}

/// A place in a bag, for errors.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Location {
    /// Bytes from the file's start: where the reader stood (MCAP, ROS 1).
    Byte(u64),
    /// A row of the `messages` table (SQLite).
    Row(i64),
}

impl std::fmt::Display for Location {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Location::Byte(b) => write!(f, "at byte {b}"),
            Location::Row(r) => write!(f, "in row {r} of table `messages`"),
        }
    }
}

/// What is wrong with a bag.
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
pub enum BagError {
    /// The bag cannot be opened or read.
    #[error("cannot read `{}`: {source}", path.display())]
    #[diagnostic(code(gridlore::bag::read))]
    Io {
        /// The file.
        path: PathBuf,
        /// The error of the operating system.
        source: std::io::Error,
    },
    /// Neither MCAP, SQLite nor ROS 1 bag magic bytes, nor a ROS 2 bag folder.
    #[error("`{}` is not a bag: its first bytes are not those of an MCAP file, a ROS 2 SQLite bag or a ROS 1 bag", path.display())]
    #[diagnostic(code(gridlore::bag::unknown), help("gridlore reads ROS 2 bags (.mcap, .db3, or their folder with metadata.yaml) and ROS 1 .bag files (format 2.0)"))]
    NotABag {
        /// The file.
        path: PathBuf,
    },
    /// The container's structure is broken: cut short, a length past the end, a bad record.
    #[error("`{}` is a corrupt or truncated {}: {reason} ({at})", path.display(), container.name())]
    #[diagnostic(code(gridlore::bag::corrupt), help("a bag cut short (a recording that did not stop cleanly) can often be repaired with `ros2 bag reindex` or `rosbag reindex`"))]
    Corrupt {
        /// The file.
        path: PathBuf,
        /// Its container.
        container: Container,
        /// Where the problem was found.
        at: Location,
        /// What is wrong.
        reason: String,
    },
    /// A message of a topic gridlore reads does not decode.
    #[error("`{}`: message {index} of `{topic}` ({at}) does not decode as {type_name}: {reason}", path.display())]
    #[diagnostic(code(gridlore::bag::message))]
    Message {
        /// The bag.
        path: PathBuf,
        /// The topic.
        topic: String,
        /// Its type.
        type_name: String,
        /// The message's number on its topic, from 1.
        index: u64,
        /// Where it is.
        at: Location,
        /// What is wrong (boxed: it would double the size of every bag result).
        reason: Box<WireError>,
    },
    /// The topic asked for is not in the bag.
    #[error("`{}` has no topic `{topic}`", path.display())]
    #[diagnostic(code(gridlore::bag::no_topic), help("its topics: {available}"))]
    NoTopic {
        /// The bag.
        path: PathBuf,
        /// The topic asked for.
        topic: String,
        /// The topics with their types.
        available: String,
    },
    /// The topic asked for carries another type, or a serialisation gridlore does not read.
    #[error("`{}`: topic `{topic}` carries `{found}`, not {expected}", path.display())]
    #[diagnostic(code(gridlore::bag::wrong_type))]
    WrongType {
        /// The bag.
        path: PathBuf,
        /// The topic.
        topic: String,
        /// Its type and encoding.
        found: String,
        /// What was expected.
        expected: String,
    },
}

impl BagError {
    /// A corruption of `container` at `offset`.
    pub fn corrupt(path: &Path, container: Container, at: Location, reason: impl Into<String>) -> BagError {
        BagError::Corrupt { path: path.to_path_buf(), container, at, reason: reason.into() }
    }
}

/// Collects topics from a container and hands the wanted messages on.
pub struct Sink<'a> {
    topics: Vec<Topic>,
    index: HashMap<(String, String), usize>,
    wanted: Vec<bool>,
    want: &'a dyn Fn(&Topic) -> bool,
    visit: &'a mut dyn FnMut(&Topic, Message<'_>) -> Result<(), BagError>,
}

impl Sink<'_> {
    /// The index of a topic, added when new (containers name a topic once per connection or file).
    pub fn topic(&mut self, name: &str, type_name: &str, encoding: Option<Encoding>) -> usize {
        let key = (name.to_string(), type_name.to_string());
        if let Some(&i) = self.index.get(&key) {
            return i;
        }
        let topic = Topic { name: key.0.clone(), type_name: key.1.clone(), encoding, count: 0, span: None };
        self.wanted.push((self.want)(&topic));
        self.topics.push(topic);
        self.index.insert(key, self.topics.len() - 1);
        self.topics.len() - 1
    }

    /// Counts a message of topic `i` and hands it on if its topic is wanted.
    ///
    /// # Errors
    /// What the visitor returns.
    pub fn message(&mut self, i: usize, message: Message<'_>) -> Result<(), BagError> {
        let Some(topic) = self.topics.get_mut(i) else { return Ok(()) };
        topic.count += 1;
        topic.span = Some(match topic.span {
            None => (message.time, message.time),
            Some((a, b)) => (a.min(message.time), b.max(message.time)),
        });
        if self.wanted[i] {
            (self.visit)(&self.topics[i], message)?;
        }
        Ok(())
    }
}

/// The files of a bag: the file itself, or the `.mcap` and `.db3` files of a ROS 2 bag folder in name order.
fn files_of(path: &Path) -> Result<Vec<PathBuf>, BagError> {
    let io = |source| BagError::Io { path: path.to_path_buf(), source };
    if !path.is_dir() {
        return Ok(vec![path.to_path_buf()]);
    }
    let mut files: Vec<PathBuf> = std::fs::read_dir(path)
        .map_err(io)?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "mcap" || e == "db3"))
        .collect();
    // rosbag2 splits a recording into `NAME_0.mcap`, `NAME_1.mcap`, ...: by number, so `_10` follows `_9`.
    files.sort_by_key(|p| split_number(p));
    if files.is_empty() {
        return Err(BagError::NotABag { path: path.to_path_buf() });
    }
    Ok(files)
}

/// A file's name split into the text before its trailing number and that number (0 without one).
fn split_number(path: &Path) -> (String, u64, String) {
    let stem = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    let digits = stem.len() - stem.trim_end_matches(|c: char| c.is_ascii_digit()).len();
    let (text, number) = stem.split_at(stem.len() - digits);
    (text.to_string(), number.parse().unwrap_or(0), path.to_string_lossy().into_owned())
}

/// The container of the file at `path`, from its first bytes.
///
/// # Errors
/// [`BagError::Io`] when it cannot be read, [`BagError::NotABag`] when no container's magic starts it.
pub fn container_of(path: &Path) -> Result<Container, BagError> {
    let mut head = [0u8; 16];
    let mut file = std::fs::File::open(path).map_err(|source| BagError::Io { path: path.to_path_buf(), source })?;
    let mut n = 0;
    while n < head.len() {
        match file.read(&mut head[n..]) {
            Ok(0) => break,
            Ok(k) => n += k,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
            Err(source) => return Err(BagError::Io { path: path.to_path_buf(), source }),
        }
    }
    Container::sniff(&head[..n]).ok_or_else(|| BagError::NotABag { path: path.to_path_buf() })
}

/// Whether `path` looks like a bag: a ROS 2 bag folder, or a file starting with a container's magic.
pub fn is_bag(path: &Path) -> bool {
    if path.is_dir() {
        return path.join("metadata.yaml").is_file() && files_of(path).is_ok();
    }
    container_of(path).is_ok()
}

/// Reads every message of the bag at `path` (a file or a ROS 2 bag folder) in
/// stored order, calling `visit` with those of the topics `want` accepts, and
/// returns every topic with its count and time span.
///
/// # Errors
/// [`BagError::Io`], [`BagError::NotABag`], [`BagError::Corrupt`] with the byte offset, or what `visit` returns.
pub fn read(
    path: &Path,
    want: &dyn Fn(&Topic) -> bool,
    visit: &mut dyn FnMut(&Topic, Message<'_>) -> Result<(), BagError>,
) -> Result<Vec<Topic>, BagError> {
    let mut sink = Sink { topics: Vec::new(), index: HashMap::new(), wanted: Vec::new(), want, visit };
    for file in files_of(path)? {
        match container_of(&file)? {
            Container::Mcap => mcap::read(&file, &mut sink)?,
            Container::Sqlite => db3::read(&file, &mut sink)?,
            Container::Ros1 => rosbag1::read(&file, &mut sink)?,
        }
    }
    Ok(sink.topics)
}

/// The topics of a bag with their counts and time spans (every message is read, none decoded).
///
/// # Errors
/// As [`read`].
pub fn topics(path: &Path) -> Result<Vec<Topic>, BagError> {
    read(path, &|_| false, &mut |_, _| Ok(()))
}

/// The topic named `name` among `topics`, checked to be `package/type` in a serialisation gridlore decodes.
///
/// # Errors
/// [`BagError::NoTopic`] listing the topics, or [`BagError::WrongType`].
pub fn find_topic<'a>(
    path: &Path,
    topics: &'a [Topic],
    name: &str,
    package: &str,
    type_name: &'static str,
) -> Result<&'a Topic, BagError> {
    let topic = topics.iter().find(|t| t.name == name).ok_or_else(|| BagError::NoTopic {
        path: path.to_path_buf(),
        topic: name.to_string(),
        available: if topics.is_empty() {
            "none".to_string()
        } else {
            topics.iter().map(|t| format!("{} ({})", t.name, t.type_name)).collect::<Vec<_>>().join(", ")
        },
    })?;
    if !topic.is(package, type_name) || topic.encoding.is_none() {
        return Err(BagError::WrongType {
            path: path.to_path_buf(),
            topic: name.to_string(),
            found: topic.type_name.clone(),
            expected: format!("{package}/{type_name}"),
        });
    }
    Ok(topic)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn split_bag_files_go_by_their_number() {
        let mut files: Vec<PathBuf> =
            ["run_10.mcap", "run_2.mcap", "run_0.mcap", "other.db3"].map(PathBuf::from).into();
        files.sort_by_key(|p| split_number(p));
        assert_eq!(files, ["other.db3", "run_0.mcap", "run_2.mcap", "run_10.mcap"].map(PathBuf::from));
    }
}
