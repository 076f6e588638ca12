//! Where full chunks go: sealed (compressed) on the writer thread, or on a thread of
//! their own while the writer fills the next chunk. Chunks are cut by size alone and
//! written in the order they were cut, so the file is the same either way.

use std::io::{self, Write};
use std::thread::JoinHandle;

use super::chunk::{Chunk, Compression, Sealed, Sealer};
use super::file::McapFile;
use super::handoff::{bounded, Receiver, Sender};

/// A chunk with the buffers its sealing will fill.
type Job = (Chunk, Sealed);

/// The chunk being filled, and where it goes when full.
pub struct ChunkPipe {
    current: Chunk,
    mode: Mode,
}

enum Mode {
    Inline(Sealer, Sealed),
    Thread {
        to: Sender<Job>,
        back: Receiver<(Job, io::Result<()>)>,
        /// The buffers of the next chunk when no chunk is being sealed; `None` while one
        /// is.
        idle: Option<Job>,
        handle: JoinHandle<()>,
    },
}

impl ChunkPipe {
    /// A pipe for chunks of channels `ids`, about `capacity` bytes each; `threaded`
    /// seals on a thread of its own.
    pub fn new(
        compression: Compression,
        ids: &[u16],
        capacity: usize,
        threaded: bool,
    ) -> io::Result<Self> {
        let sealer = Sealer::new(compression, ids)?;
        let current = Chunk::new(ids.to_vec(), capacity);
        if !threaded {
            return Ok(ChunkPipe {
                current,
                mode: Mode::Inline(sealer, Sealed::default()),
            });
        }
        let (to, jobs) = bounded::<Job>(1);
        let (done, back) = bounded(1);
        let handle = std::thread::Builder::new()
            .name("mcap-compress".into())
            .spawn(move || {
                let mut sealer = sealer;
                for (chunk, mut sealed) in jobs.iter() {
                    let r = sealer.seal(&chunk, &mut sealed);
                    if done.send(((chunk, sealed), r)).is_err() {
                        break;
                    }
                }
            })?;
        Ok(ChunkPipe {
            current: Chunk::new(ids.to_vec(), capacity),
            mode: Mode::Thread {
                to,
                back,
                idle: Some((Chunk::new(ids.to_vec(), capacity), Sealed::default())),
                handle,
            },
        })
    }

    /// The chunk being filled.
    #[inline]
    pub fn current(&mut self) -> &mut Chunk {
        &mut self.current
    }

    /// Seals the current chunk (or hands it to the sealing thread, after writing the
    /// chunk sealed before it) and starts an empty one.
    pub fn cut<W: Write>(&mut self, file: &mut McapFile<W>) -> io::Result<()> {
        match &mut self.mode {
            Mode::Inline(sealer, sealed) => {
                sealer.seal(&self.current, sealed)?;
                file.chunk(sealed)?;
                self.current.clear();
            }
            Mode::Thread { to, back, idle, .. } => {
                let (mut chunk, sealed) = match idle.take() {
                    Some(job) => job,
                    None => {
                        let (job, r) = back.recv().ok_or_else(gone)?;
                        r?;
                        file.chunk(&job.1)?;
                        job
                    }
                };
                chunk.clear();
                let full = std::mem::replace(&mut self.current, chunk);
                to.send((full, sealed)).map_err(|_| gone())?;
            }
        }
        Ok(())
    }

    /// Seals what is left and writes every chunk not yet written.
    pub fn finish<W: Write>(mut self, file: &mut McapFile<W>) -> io::Result<()> {
        if !self.current.is_empty() {
            self.cut(file)?;
        }
        if let Mode::Thread {
            to,
            back,
            idle,
            handle,
        } = self.mode
        {
            if idle.is_none() {
                let ((_, sealed), r) = back.recv().ok_or_else(gone)?;
                r?;
                file.chunk(&sealed)?;
            }
            drop(to);
            handle
                .join()
                .map_err(|_| io::Error::other("the compression thread panicked"))?;
        }
        Ok(())
    }
}

fn gone() -> io::Error {
    io::Error::other("the compression thread stopped")
}

#[cfg(test)]
mod tests {
    use std::collections::BTreeMap;

    use super::*;

    /// Two channels, 5000 steps, chunks cut at 1000 bytes.
    fn write(compression: Compression, threaded: bool) -> Vec<u8> {
        let mut f = McapFile::create(Vec::new(), "test").unwrap();
        let s = f
            .add_schema("ferrolink/msg/T", "ros2msg", b"float64 y\n")
            .unwrap();
        let ids = [
            f.add_channel(s, "/a", "cdr", &BTreeMap::new()).unwrap(),
            f.add_channel(s, "/b", "cdr", &BTreeMap::new()).unwrap(),
        ];
        f.attach("source/x.yaml", "application/yaml", b"version: 1\n")
            .unwrap();
        let mut pipe = ChunkPipe::new(compression, &ids, 4096, threaded).unwrap();
        for k in 0..5000u64 {
            for slot in 0..2 {
                let out = pipe.current().message(slot, k as u32, k * 1000, 12);
                out.extend_from_slice(&[0, 1, 0, 0]);
                out.extend_from_slice(&((k * slot as u64) as f64).to_le_bytes());
            }
            if pipe.current().len() >= 1000 {
                pipe.cut(&mut f).unwrap();
            }
        }
        pipe.finish(&mut f).unwrap();
        f.metadata("run_end", &BTreeMap::new()).unwrap();
        f.finish().unwrap()
    }

    #[test]
    fn sealing_on_a_thread_writes_the_same_file() {
        let c = Compression::Zstd(-3);
        assert!(write(c, false) == write(c, true));
    }

    #[test]
    fn the_mcap_crate_reads_every_message_and_every_crc_holds() {
        for c in [Compression::Zstd(-3), Compression::None] {
            let bytes = write(c, false);
            let summary = mcap::read::Summary::read(&bytes).unwrap().unwrap();
            let stats = summary.stats.as_ref().unwrap();
            assert_eq!(stats.message_count, 10_000);
            assert_eq!((stats.channel_count, stats.attachment_count), (2, 1));
            assert!(summary.chunk_indexes.len() > 10);
            let msgs: Vec<_> = mcap::MessageStream::new(&bytes)
                .unwrap()
                .collect::<Result<_, _>>()
                .unwrap();
            assert_eq!(msgs.len(), 10_000);
            let last = &msgs[9_999];
            assert_eq!(
                (last.channel.topic.as_str(), last.log_time),
                ("/b", 4_999_000)
            );
            assert_eq!(&last.data[4..], &4999.0f64.to_le_bytes());
            // Every chunk through the indexed path, as Foxglove reads them.
            let mut n = 0;
            for ci in &summary.chunk_indexes {
                n += summary.stream_chunk(&bytes, ci).unwrap().count();
            }
            assert_eq!(n, 10_000);
            // The data end's CRC covers the data section, the footer's the summary.
            let u64_at = |at: usize| u64::from_le_bytes(bytes[at..at + 8].try_into().unwrap());
            let u32_at = |at: usize| u32::from_le_bytes(bytes[at..at + 4].try_into().unwrap());
            let footer = bytes.len() - 8 - 29;
            let summary_start = u64_at(footer + 9) as usize;
            let data_end = summary_start - 13;
            assert_eq!(u32_at(data_end + 9), crc32fast::hash(&bytes[..data_end]));
            assert_eq!(
                u32_at(footer + 25),
                crc32fast::hash(&bytes[summary_start..footer + 25])
            );
            assert!(super::super::scan::walk(&bytes, |_, _| Ok(
                super::super::scan::Flow::Continue
            ))
            .is_none());
        }
    }
}
