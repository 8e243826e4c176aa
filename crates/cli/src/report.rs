//! Error text for the terminal: the chain of causes once each, with the
//! operating system's terse messages turned into what to check.

use std::io::ErrorKind;

/// `error`'s chain joined by ": ", each cause once (a message that already
/// ends with its source's text gives it up to the plainer wording).
pub(crate) fn report(error: &anyhow::Error) -> String {
    let mut parts: Vec<String> = Vec::new();
    for cause in error.chain() {
        let raw = cause.to_string();
        let mut text = match cause.downcast_ref::<std::io::Error>() {
            Some(io) => explain_io(io),
            None => raw.clone(),
        };
        // "a.glb: cannot read the mesh: a.glb: truncated": the file once.
        if let Some(file) = parts.first().and_then(|p| p.split(": ").next()) {
            if let Some(rest) = text.strip_prefix(&format!("{file}: ")) {
                text = rest.to_string();
            }
        }
        if let Some(last) = parts.last_mut() {
            if let Some(head) = last.strip_suffix(&raw) {
                *last = head.trim_end_matches([':', ' ']).to_string();
            }
        }
        if !parts.iter().any(|p| p.ends_with(&text)) {
            parts.push(text);
        }
    }
    parts.retain(|p| !p.is_empty());
    parts.join(": ")
}

/// An I/O error as what to check.
fn explain_io(e: &std::io::Error) -> String {
    match e.kind() {
        ErrorKind::NotFound => "no such file or folder: check the path".into(),
        ErrorKind::PermissionDenied => {
            "permission denied: check the permissions of the file and its folder".into()
        }
        ErrorKind::IsADirectory => "that is a folder: give a file name".into(),
        ErrorKind::AlreadyExists => "a file of that name is in the way".into(),
        ErrorKind::NotADirectory => "a part of the path is a file, not a folder".into(),
        ErrorKind::StorageFull => "no space left on the device: free some space".into(),
        ErrorKind::ReadOnlyFilesystem => "the file system is read-only: write elsewhere".into(),
        ErrorKind::UnexpectedEof => "the file ends early: it is truncated or damaged".into(),
        ErrorKind::InvalidFilename => "the file name is too long or invalid".into(),
        _ => e.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::report;
    use anyhow::Context;

    #[test]
    fn each_cause_once_in_plain_words() {
        let io = std::io::Error::from(std::io::ErrorKind::NotFound);
        let raw = io.to_string();
        let e = Err::<(), _>(io)
            .context(format!("x.ron: cannot read: {raw}"))
            .unwrap_err();
        assert_eq!(
            report(&e),
            "x.ron: cannot read: no such file or folder: check the path"
        );
        let e = Err::<(), _>(std::io::Error::from(std::io::ErrorKind::PermissionDenied))
            .context("out.png: cannot write")
            .unwrap_err();
        assert_eq!(
            report(&e),
            "out.png: cannot write: permission denied: check the permissions of the file and its folder"
        );
        let e = Err::<(), _>(anyhow::anyhow!("a.glb: truncated"))
            .context("a.glb: cannot read the mesh")
            .unwrap_err();
        assert_eq!(report(&e), "a.glb: cannot read the mesh: truncated");
        let plain = anyhow::anyhow!("no built-in scene `x`");
        assert_eq!(report(&plain), "no built-in scene `x`");
    }
}
