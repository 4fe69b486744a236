//! Decoding of the `fmuResourceLocation` URI that fmi2Instantiate receives (FMI 2.0 section
//! 2.1.5: "URI according to RFC 3986 of the resources directory of the unzipped FMU").
//!
//! Accepted forms: `file:///abs/path`, `file://localhost/abs/path`, `file:/abs/path` (the short
//! form some importers send), each percent-encoded (`%20` for a space), and, leniently, a plain
//! absolute path. A remote host or another scheme is rejected with a message saying so.
//!
//! FMI 3's `resourcePath` is a path, not a URI (FMI 3.0 section 2.3.1):
//! [`resource_path_directory`] takes it as one (no percent-decoding), accepts a `file:` URI as
//! well, and names `resourcePath` in its messages.

use std::path::PathBuf;

/// Why a resource location could not be turned into a local directory.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ResourceError {
    Empty,
    NotFileUri(String),
    RemoteHost { uri: String, host: String },
    BadPercentEncoding { uri: String, position: usize },
    NotAbsolute(String),
}

impl ResourceError {
    /// The message, naming the argument the location came in (`fmuResourceLocation` of FMI 2,
    /// `resourcePath` of FMI 3).
    pub fn message(&self, argument: &str) -> String {
        match self {
            ResourceError::Empty => format!("{argument} is empty"),
            ResourceError::NotFileUri(uri) => {
                format!("{argument} '{uri}' is not a file: URI (only local files are supported)")
            }
            ResourceError::RemoteHost { uri, host } => format!(
                "{argument} '{uri}' names the remote host '{host}' (only local files are supported)"
            ),
            ResourceError::BadPercentEncoding { uri, position } => {
                format!("{argument} '{uri}' has an invalid percent-encoding at byte {position}")
            }
            ResourceError::NotAbsolute(uri) => {
                format!("{argument} '{uri}' does not name an absolute path")
            }
        }
    }
}

impl std::fmt::Display for ResourceError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message("fmuResourceLocation"))
    }
}

impl std::error::Error for ResourceError {}

/// The local directory a resource location URI designates.
pub fn resource_directory(uri: &str) -> Result<PathBuf, ResourceError> {
    if uri.is_empty() {
        return Err(ResourceError::Empty);
    }
    if uri.starts_with('/') {
        return Ok(PathBuf::from(uri));
    }
    let rest = strip_prefix_ignore_case(uri, "file:")
        .ok_or_else(|| ResourceError::NotFileUri(uri.to_string()))?;
    let encoded_path = match rest.strip_prefix("//") {
        Some(authority_and_path) => {
            let split = authority_and_path
                .find('/')
                .unwrap_or(authority_and_path.len());
            let (host, path) = authority_and_path.split_at(split);
            if !(host.is_empty() || host.eq_ignore_ascii_case("localhost")) {
                return Err(ResourceError::RemoteHost {
                    uri: uri.to_string(),
                    host: host.to_string(),
                });
            }
            path
        }
        None => rest,
    };
    let encoded_path = encoded_path
        .split(['?', '#'])
        .next()
        .unwrap_or(encoded_path);
    if !encoded_path.starts_with('/') {
        return Err(ResourceError::NotAbsolute(uri.to_string()));
    }
    let bytes =
        percent_decode(encoded_path).map_err(|position| ResourceError::BadPercentEncoding {
            uri: uri.to_string(),
            position: position + (uri.len() - encoded_path.len()),
        })?;
    Ok(path_from_bytes(bytes))
}

/// The local directory FMI 3's `resourcePath` designates: the absolute path of the resources
/// directory (FMI 3.0 section 2.3.1), or, leniently, a `file:` URI as FMI 2 passed it. The
/// messages name `resourcePath` and say that a path is expected.
pub fn resource_path_directory(path: &str) -> Result<PathBuf, String> {
    if path.is_empty() {
        return Err(
            "resourcePath is empty: pass the absolute path of the FMU's resources directory".into(),
        );
    }
    match resource_directory(path) {
        Ok(directory) => Ok(directory),
        Err(ResourceError::NotFileUri(_)) => Err(format!(
            "resourcePath '{path}' is not an absolute path: pass the absolute path of the FMU's resources directory, e.g. '/tmp/fmu/resources/'"
        )),
        Err(other) => Err(other.message("resourcePath")),
    }
}

fn strip_prefix_ignore_case<'a>(text: &'a str, prefix: &str) -> Option<&'a str> {
    let head = text.get(..prefix.len())?;
    head.eq_ignore_ascii_case(prefix)
        .then(|| &text[prefix.len()..])
}

/// Decodes `%XX` escapes; the error is the byte offset of a malformed escape.
fn percent_decode(text: &str) -> Result<Vec<u8>, usize> {
    let bytes = text.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = bytes.get(i + 1..i + 3).ok_or(i)?;
            let high = hex_value(hex[0]).ok_or(i)?;
            let low = hex_value(hex[1]).ok_or(i)?;
            out.push(high << 4 | low);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    Ok(out)
}

fn hex_value(digit: u8) -> Option<u8> {
    match digit {
        b'0'..=b'9' => Some(digit - b'0'),
        b'a'..=b'f' => Some(digit - b'a' + 10),
        b'A'..=b'F' => Some(digit - b'A' + 10),
        _ => None,
    }
}

#[cfg(unix)]
fn path_from_bytes(bytes: Vec<u8>) -> PathBuf {
    use std::os::unix::ffi::OsStringExt;
    PathBuf::from(std::ffi::OsString::from_vec(bytes))
}

#[cfg(not(unix))]
fn path_from_bytes(bytes: Vec<u8>) -> PathBuf {
    PathBuf::from(String::from_utf8_lossy(&bytes).into_owned())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dir(uri: &str) -> PathBuf {
        resource_directory(uri).unwrap()
    }

    #[test]
    fn the_three_file_uri_forms_give_the_same_directory() {
        let expected = PathBuf::from("/tmp/fmu/resources");
        assert_eq!(dir("file:///tmp/fmu/resources"), expected);
        assert_eq!(dir("file://localhost/tmp/fmu/resources"), expected);
        assert_eq!(dir("file:/tmp/fmu/resources"), expected);
        assert_eq!(dir("FILE:///tmp/fmu/resources"), expected);
        assert_eq!(dir("/tmp/fmu/resources"), expected);
        assert_eq!(
            dir("file:///tmp/fmu/resources/"),
            PathBuf::from("/tmp/fmu/resources/")
        );
    }

    #[test]
    fn percent_escapes_are_decoded() {
        assert_eq!(
            dir("file:///tmp/my%20dir/res%2Fx"),
            PathBuf::from("/tmp/my dir/res/x")
        );
        // UTF-8 "ü" is %C3%BC
        assert_eq!(dir("file:///tmp/%C3%BC"), PathBuf::from("/tmp/ü"));
    }

    #[test]
    fn fmi3_resource_paths_are_paths_and_messages_name_resource_path() {
        let expected = PathBuf::from("/tmp/my%20dir/resources/");
        assert_eq!(
            resource_path_directory("/tmp/my%20dir/resources/"),
            Ok(expected),
            "a path is not percent-decoded"
        );
        assert_eq!(
            resource_path_directory("file:///tmp/my%20dir/"),
            Ok(PathBuf::from("/tmp/my dir/"))
        );
        for (bad, says) in [
            ("", "resourcePath is empty"),
            (
                "resources/",
                "resourcePath 'resources/' is not an absolute path",
            ),
            (
                "C:relative",
                "resourcePath 'C:relative' is not an absolute path",
            ),
            (
                "file://server/x/",
                "resourcePath 'file://server/x/' names the remote host",
            ),
            (
                "file:///tmp/%zz",
                "resourcePath 'file:///tmp/%zz' has an invalid percent",
            ),
        ] {
            let message = resource_path_directory(bad).unwrap_err();
            assert!(message.starts_with(says), "{bad:?}: {message}");
            assert!(!message.contains("fmuResourceLocation"), "{message}");
        }
    }

    #[test]
    fn bad_locations_are_explained() {
        assert_eq!(resource_directory(""), Err(ResourceError::Empty));
        assert!(matches!(
            resource_directory("http://example.org/x"),
            Err(ResourceError::NotFileUri(_))
        ));
        assert!(matches!(
            resource_directory("file://server/share/x"),
            Err(ResourceError::RemoteHost { host, .. }) if host == "server"
        ));
        assert!(matches!(
            resource_directory("file:///tmp/%2"),
            Err(ResourceError::BadPercentEncoding { position: 12, .. })
        ));
        assert!(matches!(
            resource_directory("file:///tmp/%zz"),
            Err(ResourceError::BadPercentEncoding { .. })
        ));
        assert!(matches!(
            resource_directory("file:relative/x"),
            Err(ResourceError::NotAbsolute(_))
        ));
    }
}
