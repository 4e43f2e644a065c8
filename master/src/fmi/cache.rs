//! The persistent cache of unpacked FMUs (libcosim keeps one too): an FMU
//! archive is unpacked once into a folder named by the SHA-256 of its bytes
//! and reused by later runs and by every case of a campaign, instead of
//! being unpacked into a temporary folder by each process.
//!
//! - Where: `DP_MASTER_CACHE` (a folder; `off` or empty switches the cache
//!   off), else `$XDG_CACHE_HOME/dp-master/fmu`, else
//!   `$HOME/.cache/dp-master/fmu`. When none can be made, FMUs are unpacked
//!   into temporary folders as without a cache.
//! - What is kept: the [`KEEP`] most recently used FMUs; older ones are
//!   removed when a new one is added.
//! - Safety: an entry is unpacked into a private folder with the same
//!   checks as always ([`super::unpack`]) and renamed into place only when
//!   complete, with a marker that records its size; a reuse checks that
//!   size against the limits in force ([`super::Limits`]), so raising or
//!   lowering them behaves as without the cache. Folders left half-made by
//!   processes that died are removed.

use std::path::{Path, PathBuf};

/// The environment variable that moves or switches off the cache.
pub const CACHE_ENV: &str = "DP_MASTER_CACHE";

/// How many unpacked FMUs the cache keeps (the most recently used).
pub const KEEP: usize = 32;

/// The marker of a complete entry: `entries N bytes B md M` (M: the size
/// of its modelDescription.xml).
const MARKER: &str = ".dp-master-complete";

/// The cache folder, or `None` when it is switched off.
pub fn root() -> Option<PathBuf> {
    match std::env::var_os(CACHE_ENV) {
        Some(v) if v.is_empty() || v == "off" => None,
        Some(v) => Some(PathBuf::from(v)),
        None => {
            let base = std::env::var_os("XDG_CACHE_HOME")
                .filter(|v| !v.is_empty())
                .map(PathBuf::from)
                .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".cache")))?;
            Some(base.join("dp-master").join("fmu"))
        }
    }
}

/// The folder `archive` is unpacked in, and the archive's SHA-256 (the
/// cache's key), from the cache: unpacked there by
/// `unpack` (which returns the entries and bytes it wrote) if it is not yet.
/// `None`: no cache to use (switched off, not writable, or an entry larger
/// than the limits in force): the caller unpacks into a temporary folder,
/// which then refuses an archive over the limits with the usual message.
/// `Some(Err)`: unpacking failed (the archive's fault; nothing is left).
pub fn unpacked(
    archive: &Path,
    unpack: impl Fn(&Path) -> Result<(usize, u64), String>,
) -> Option<Result<(PathBuf, String), String>> {
    let root = root()?;
    std::fs::create_dir_all(&root).ok()?;
    let key = crate::util::sha256_hex(archive).ok()?;
    let dir = root.join(&key);
    if let Some(ok) = reuse(&dir) {
        return ok.then_some(Ok((dir, key)));
    }
    let partial = root.join(format!(
        ".partial-{}-{}-{}",
        std::process::id(),
        &key[..16],
        std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map(|d| d.as_nanos())
            .unwrap_or(0)
    ));
    std::fs::create_dir(&partial).ok()?;
    let (entries, bytes) = match unpack(&partial) {
        Ok(n) => n,
        Err(e) => {
            let _ = std::fs::remove_dir_all(&partial);
            return Some(Err(e));
        }
    };
    let md = std::fs::metadata(partial.join("modelDescription.xml")).map_or(0, |m| m.len());
    let marked = std::fs::write(
        partial.join(MARKER),
        format!("entries {entries} bytes {bytes} md {md}\n"),
    );
    if marked.is_err() || std::fs::rename(&partial, &dir).is_err() {
        // Another process put it in place first (or the disk is full).
        let _ = std::fs::remove_dir_all(&partial);
        return match reuse(&dir) {
            Some(true) => Some(Ok((dir, key))),
            _ => None,
        };
    }
    sweep(&root, &dir);
    Some(Ok((dir, key)))
}

/// Whether a complete entry can be reused under the limits in force
/// (`None`: no complete entry); a reuse marks it as recently used.
fn reuse(dir: &Path) -> Option<bool> {
    let marker = dir.join(MARKER);
    let text = std::fs::read_to_string(&marker).ok()?;
    let w: Vec<&str> = text.split_whitespace().collect();
    let ["entries", n, "bytes", b, "md", m] = w[..] else {
        return Some(false);
    };
    let (Ok(n), Ok(b), Ok(m)) = (n.parse::<usize>(), b.parse::<u64>(), m.parse::<u64>()) else {
        return Some(false);
    };
    let lim = super::Limits::current().ok()?;
    if n > lim.entries || b > lim.unpacked || m > lim.md_bytes {
        return Some(false);
    }
    if let Ok(f) = std::fs::OpenOptions::new().append(true).open(&marker) {
        let _ = f.set_modified(std::time::SystemTime::now());
    }
    Some(true)
}

/// After adding `keep`: remove half-made folders of processes that no
/// longer run, and all but the [`KEEP`] most recently used entries (never
/// `keep`).
fn sweep(root: &Path, keep: &Path) {
    let Ok(rd) = std::fs::read_dir(root) else {
        return;
    };
    let mut entries = vec![];
    for e in rd.filter_map(|e| e.ok()) {
        let name = e.file_name().to_string_lossy().to_string();
        if let Some(rest) = name.strip_prefix(".partial-") {
            let pid = rest.split('-').next().and_then(|p| p.parse::<u32>().ok());
            if pid.is_some_and(|p| !crate::util::process_alive(p)) {
                let _ = std::fs::remove_dir_all(e.path());
            }
            continue;
        }
        let used = std::fs::metadata(e.path().join(MARKER)).and_then(|m| m.modified());
        if let Ok(t) = used {
            entries.push((t, e.path()));
        }
    }
    if entries.len() <= KEEP {
        return;
    }
    entries.sort();
    let excess = entries.len() - KEEP;
    for (_, p) in entries.into_iter().take(excess) {
        if p != keep {
            let _ = std::fs::remove_dir_all(p);
        }
    }
}
