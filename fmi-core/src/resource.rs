//! fmuResourceLocation: the URI of the unpacked `resources` folder.

use std::path::PathBuf;

/// The local path of a `file:` URI: `file:///a/b`, `file:/a/b`, `file://localhost/a/b`,
/// percent-encoded, with or without a trailing slash. `None` for other schemes or bad escapes.
pub fn file_uri_to_path(uri: &str) -> Option<PathBuf> {
    let rest = uri.strip_prefix("file:")?;
    let path = if let Some(after) = rest.strip_prefix("//") {
        // authority: empty or localhost
        let slash = after.find('/')?;
        let authority = &after[..slash];
        if !(authority.is_empty() || authority.eq_ignore_ascii_case("localhost")) {
            return None;
        }
        &after[slash..]
    } else if rest.starts_with('/') {
        rest
    } else {
        return None;
    };
    let decoded = percent_decode(path)?;
    let trimmed = if decoded.len() > 1 {
        decoded.trim_end_matches('/')
    } else {
        decoded.as_str()
    };
    Some(PathBuf::from(trimmed))
}

fn percent_decode(s: &str) -> Option<String> {
    let mut out = Vec::with_capacity(s.len());
    let mut i = 0;
    while let Some(&b) = s.as_bytes().get(i) {
        if b == b'%' {
            let hex = s.get(i + 1..i + 3)?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(b);
            i += 1;
        }
    }
    String::from_utf8(out).ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn accepts_the_forms_masters_send() {
        let p = |s: &str| file_uri_to_path(s).map(|p| p.to_string_lossy().into_owned());
        assert_eq!(
            p("file:///tmp/fmu/resources").as_deref(),
            Some("/tmp/fmu/resources")
        );
        assert_eq!(
            p("file:///tmp/fmu/resources/").as_deref(),
            Some("/tmp/fmu/resources")
        );
        assert_eq!(
            p("file:/tmp/fmu/resources").as_deref(),
            Some("/tmp/fmu/resources")
        );
        assert_eq!(p("file://localhost/tmp/x").as_deref(), Some("/tmp/x"));
        assert_eq!(
            p("file:///tmp/a%20b/r%25s").as_deref(),
            Some("/tmp/a b/r%s")
        );
        assert_eq!(p("file:///"), Some("/".into()));
    }

    #[test]
    fn refuses_what_is_not_a_local_file() {
        assert!(file_uri_to_path("http://host/x").is_none());
        assert!(file_uri_to_path("file://otherhost/x").is_none());
        assert!(file_uri_to_path("file:relative").is_none());
        assert!(file_uri_to_path("file:///bad%zzescape").is_none());
        assert!(file_uri_to_path("file:///cut%2").is_none());
    }
}
