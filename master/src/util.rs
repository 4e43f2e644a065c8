//! Small helpers.

/// Levenshtein distance.
pub fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut cur = vec![i + 1; b.len() + 1];
        for (j, cb) in b.iter().enumerate() {
            cur[j + 1] = (prev[j] + (ca != *cb) as usize)
                .min(prev[j + 1] + 1)
                .min(cur[j] + 1);
        }
        prev = cur;
    }
    prev[b.len()]
}

/// The `n` candidates closest to `name`, best first.
pub fn closest<'a>(name: &str, candidates: impl Iterator<Item = &'a str>, n: usize) -> Vec<String> {
    let mut v: Vec<(usize, &str)> = candidates.map(|c| (edit_distance(name, c), c)).collect();
    v.sort();
    v.into_iter().take(n).map(|(_, c)| c.to_string()).collect()
}

/// A path as people read it: `a/./b/../c` is `a/c` (lexically, like
/// Python's `os.path.normpath`; a `..` at the start of a relative path
/// stays). For the paths a run prints and writes (`scenarios/../target/fmu`
/// becomes `target/fmu`).
pub fn normalize(p: &std::path::Path) -> std::path::PathBuf {
    use std::path::Component;
    let mut out: Vec<Component> = Vec::new();
    for c in p.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir => match out.last() {
                Some(Component::Normal(_)) => {
                    out.pop();
                }
                Some(Component::RootDir) | Some(Component::Prefix(_)) => {}
                _ => out.push(c),
            },
            _ => out.push(c),
        }
    }
    if out.is_empty() {
        return std::path::PathBuf::from(".");
    }
    out.iter().collect()
}

/// Whether a process with this id runs (this process, or one `/proc`
/// shows): leftovers named after a pid that does not are a dead
/// process's and may be removed.
pub fn process_alive(pid: u32) -> bool {
    pid == std::process::id() || std::path::Path::new(&format!("/proc/{pid}")).exists()
}

/// "a parameter", "an input", "an Integer": the word with its article.
pub fn with_article(word: &str) -> String {
    let an = word
        .chars()
        .next()
        .is_some_and(|c| "aeiouAEIOU".contains(c));
    format!("{} {word}", if an { "an" } else { "a" })
}

/// Die quietly on a closed pipe (`dp-master info x.fmu | head`), as Unix
/// tools do, instead of panicking in `println!` (exit 101): the default
/// action for SIGPIPE, which the Rust runtime sets to ignore.
pub fn default_sigpipe() {
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}

/// Feed a file's bytes into a SHA-256, read in 64 kB blocks.
pub fn sha256_file(h: &mut sha2::Sha256, path: &std::path::Path) -> std::io::Result<()> {
    use sha2::Digest;
    use std::io::Read;
    let mut f = std::fs::File::open(path)?;
    let mut buf = vec![0u8; 1 << 16];
    loop {
        let n = f.read(&mut buf)?;
        if n == 0 {
            return Ok(());
        }
        h.update(&buf[..n]);
    }
}

/// A digest as lower-case hex.
pub fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

#[cfg(test)]
mod tests {
    use super::normalize;
    use std::path::Path;

    #[test]
    fn paths_are_normalised_lexically() {
        for (a, b) in [
            ("scenarios/../target/fmu/x.fmu", "target/fmu/x.fmu"),
            ("./a/./b", "a/b"),
            ("../a/../../b", "../../b"),
            ("/x/../../y", "/y"),
            ("a/..", "."),
        ] {
            assert_eq!(normalize(Path::new(a)), Path::new(b), "{a}");
        }
    }
}
