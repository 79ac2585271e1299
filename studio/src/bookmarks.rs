//! Bookmarks of a recording: moments a user named (a key and a name),
//! kept inside the MCAP file as one metadata record,
//! [`METADATA_NAME`], so that they travel with the file and come back when
//! it is opened again (Foxglove lists the record among the file's
//! metadata too).
//!
//! The record maps `"<t_ms>"` (receive time, ms since the Unix epoch,
//! zero-padded to 20 digits so the keys sort by time, with `#n` added for
//! a second bookmark at the same millisecond) to the bookmark's name.
//! Saving rewrites the file (MCAP is written once, front to back): every
//! schema, channel and message with its ids, every other metadata record
//! and attachment, then the bookmarks; the new file replaces the old one
//! atomically, so a crash leaves one or the other.

use std::collections::BTreeMap;
use std::io::Cursor;
use std::path::{Path, PathBuf};

use mcap::read::{LinearReader, Options};
use mcap::records::{MessageHeader, Metadata, Record};

/// The name of the metadata record that holds the bookmarks.
pub const METADATA_NAME: &str = "thinkingcap.bookmarks";
/// The longest bookmark name kept, characters.
pub const MAX_NAME: usize = 200;
/// The most bookmarks a recording keeps.
pub const MAX_BOOKMARKS: usize = 10_000;

#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord)]
pub struct Bookmark {
    pub t_ms: u64,
    pub name: String,
}

impl Bookmark {
    /// A bookmark, its name trimmed and cut to [`MAX_NAME`] characters.
    pub fn new(t_ms: u64, name: &str) -> Self {
        let name: String = name.trim().chars().take(MAX_NAME).collect();
        Self {
            t_ms,
            name: if name.is_empty() {
                "bookmark".into()
            } else {
                name
            },
        }
    }
}

/// Why bookmarks could not be saved; each names the file.
#[derive(Debug, thiserror::Error)]
pub enum BookmarkError {
    #[error("cannot read {}: {source}", path.display())]
    Read {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{}: {why}", path.display())]
    Mcap { path: PathBuf, why: String },
    #[error("cannot write {}: {source}", path.display())]
    Write {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{count} bookmarks: a recording keeps at most {MAX_BOOKMARKS}")]
    TooMany { count: usize },
}

/// The metadata record of `bookmarks`.
pub fn to_metadata(bookmarks: &[Bookmark]) -> Metadata {
    let mut metadata = BTreeMap::new();
    for b in bookmarks {
        let base = format!("{:020}", b.t_ms);
        let mut key = base.clone();
        let mut n = 1;
        while metadata.contains_key(&key) {
            n += 1;
            key = format!("{base}#{n}");
        }
        metadata.insert(key, b.name.clone());
    }
    Metadata {
        name: METADATA_NAME.to_owned(),
        metadata,
    }
}

/// The bookmarks of a metadata record (entries that are not one are
/// skipped), in time order.
pub fn from_metadata(m: &Metadata) -> Vec<Bookmark> {
    let mut out: Vec<Bookmark> = m
        .metadata
        .iter()
        .filter_map(|(k, v)| {
            let t = k.split('#').next()?.parse().ok()?;
            Some(Bookmark::new(t, v))
        })
        .take(MAX_BOOKMARKS)
        .collect();
    out.sort();
    out
}

/// The bookmarks saved in an MCAP file's bytes (the last record of them
/// wins; none when there is none or the file cannot be read that far).
pub fn read(bytes: &[u8]) -> Vec<Bookmark> {
    let Ok(reader) = LinearReader::new_with_options(bytes, Options::IgnoreEndMagic.into()) else {
        return Vec::new();
    };
    let mut found = Vec::new();
    for record in reader {
        match record {
            Ok(Record::Metadata(m)) if m.name == METADATA_NAME => found = from_metadata(&m),
            Ok(_) => {}
            // A damaged end: what came before stands.
            Err(_) => break,
        }
    }
    found
}

/// Save `bookmarks` inside the recording at `path` (replacing the ones it
/// had); returns how many were saved.
pub fn save(path: &Path, bookmarks: &[Bookmark]) -> Result<usize, BookmarkError> {
    if bookmarks.len() > MAX_BOOKMARKS {
        return Err(BookmarkError::TooMany {
            count: bookmarks.len(),
        });
    }
    let bytes = std::fs::read(path).map_err(|source| BookmarkError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    let mcap_error = |e: mcap::McapError| BookmarkError::Mcap {
        path: path.to_path_buf(),
        why: e.to_string(),
    };
    let rewritten = rewrite(&bytes, bookmarks).map_err(mcap_error)?;
    runtime::fsutil::write_atomic(path, &rewritten).map_err(|source| BookmarkError::Write {
        path: path.to_path_buf(),
        source,
    })?;
    Ok(bookmarks.len())
}

/// The file's content again, with `bookmarks` as its bookmark record.
fn rewrite(bytes: &[u8], bookmarks: &[Bookmark]) -> Result<Vec<u8>, mcap::McapError> {
    let mut writer = runtime::recording::write_options().create(Cursor::new(Vec::new()))?;
    let mut schemas: BTreeMap<u16, u16> = BTreeMap::new();
    let mut channels: BTreeMap<u16, u16> = BTreeMap::new();
    let stream = mcap::MessageStream::new_with_options(bytes, Options::IgnoreEndMagic.into())?;
    for m in stream {
        let Ok(m) = m else {
            break; // a damaged end: keep what came before
        };
        let channel = match channels.get(&m.channel.id) {
            Some(c) => *c,
            None => {
                let schema = match &m.channel.schema {
                    Some(s) => match schemas.get(&s.id) {
                        Some(id) => *id,
                        None => {
                            let id = writer.add_schema(&s.name, &s.encoding, &s.data)?;
                            schemas.insert(s.id, id);
                            id
                        }
                    },
                    None => 0,
                };
                let id = writer.add_channel(
                    schema,
                    &m.channel.topic,
                    &m.channel.message_encoding,
                    &m.channel.metadata,
                )?;
                channels.insert(m.channel.id, id);
                id
            }
        };
        writer.write_to_known_channel(
            &MessageHeader {
                channel_id: channel,
                sequence: m.sequence,
                log_time: m.log_time,
                publish_time: m.publish_time,
            },
            &m.data,
        )?;
    }
    for record in LinearReader::new_with_options(bytes, Options::IgnoreEndMagic.into())? {
        match record {
            Ok(Record::Metadata(m)) if m.name != METADATA_NAME => writer.write_metadata(&m)?,
            Ok(Record::Attachment { header, data, .. }) => writer.attach(&mcap::Attachment {
                log_time: header.log_time,
                create_time: header.create_time,
                name: header.name,
                media_type: header.media_type,
                data,
            })?,
            Ok(_) => {}
            Err(_) => break,
        }
    }
    writer.write_metadata(&to_metadata(bookmarks))?;
    writer.finish()?;
    Ok(writer.into_inner().into_inner())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bookmarks_round_trip_through_their_metadata_record() {
        let marks = vec![
            Bookmark::new(1_700_000_000_500, "kick-off"),
            Bookmark::new(1_700_000_000_500, "  the same moment  "),
            Bookmark::new(1_700_000_009_000, &"x".repeat(500)),
            Bookmark::new(1_700_000_010_000, ""),
        ];
        let m = to_metadata(&marks);
        assert_eq!(m.name, METADATA_NAME);
        assert_eq!(m.metadata.len(), 4);
        let back = from_metadata(&m);
        let mut want = marks.clone();
        want.sort();
        assert_eq!(back, want);
        assert_eq!(
            back[0].name.len().max(back[1].name.len()),
            "the same moment".len()
        );
        assert_eq!(back[2].name.chars().count(), MAX_NAME);
        assert_eq!(back[3].name, "bookmark");
        // Entries that are not bookmarks are skipped.
        let mut odd = m.clone();
        odd.metadata.insert("not a time".into(), "x".into());
        assert_eq!(from_metadata(&odd).len(), 4);
    }
}
