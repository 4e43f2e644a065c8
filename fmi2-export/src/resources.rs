//! `fmuResourceLocation` as importers send it.

use std::path::PathBuf;

/// Turn a resource location into a folder path. Accepts `file:///abs`,
/// `file:/abs`, `file://localhost/abs`, percent-encoding, with or without a
/// trailing slash; `None` for NULL or empty. Other schemes are an error.
pub fn resource_dir(location: Option<&str>) -> Result<Option<PathBuf>, String> {
    let Some(loc) = location.map(str::trim).filter(|s| !s.is_empty()) else {
        return Ok(None);
    };
    if !loc.contains(':') || loc.starts_with('/') {
        // Some importers hand a plain path; accept it as such.
        return Ok(Some(PathBuf::from(loc)));
    }
    let url = url::Url::parse(loc)
        .map_err(|e| format!("fmuResourceLocation {loc:?} is not a valid URI: {e}"))?;
    if url.scheme() != "file" {
        return Err(format!(
            "fmuResourceLocation {loc:?}: scheme {:?} is not supported (expected file:)",
            url.scheme()
        ));
    }
    let mut u = url.clone();
    if u.host_str() == Some("localhost") {
        let _ = u.set_host(None);
    }
    u.to_file_path()
        .map(Some)
        .map_err(|_| format!("fmuResourceLocation {loc:?} does not name a local folder"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn forms_importers_send() {
        let want = Some(PathBuf::from("/tmp/a b/resources"));
        assert_eq!(
            resource_dir(Some("file:///tmp/a%20b/resources")).unwrap(),
            want
        );
        assert_eq!(
            resource_dir(Some("file:///tmp/a%20b/resources/"))
                .unwrap()
                .unwrap(),
            PathBuf::from("/tmp/a b/resources/")
        );
        assert_eq!(
            resource_dir(Some("file:/tmp/a%20b/resources")).unwrap(),
            want
        );
        assert_eq!(
            resource_dir(Some("file://localhost/tmp/a%20b/resources")).unwrap(),
            want
        );
        assert_eq!(resource_dir(Some("/tmp/a b/resources")).unwrap(), want);
        assert_eq!(resource_dir(None).unwrap(), None);
        assert_eq!(resource_dir(Some("")).unwrap(), None);
        assert!(resource_dir(Some("http://example.org/r"))
            .unwrap_err()
            .contains("scheme"));
    }
}
