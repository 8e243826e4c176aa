//! The event stream (Server-Sent Events): each open page holds one, and
//! hears of every reload, good or broken, as one `scene` event whose data
//! is the scene's state. A comment every [`KEEPALIVE`] finds the pages
//! that went away; between events nothing runs.

use std::io::Write;
use std::sync::Mutex;
use std::time::Duration;

/// The most pages listening at once; more are refused with 503.
pub const MAX_LISTENERS: usize = 32;

/// How often a silent stream is written to, to notice closed pages.
pub const KEEPALIVE: Duration = Duration::from_secs(20);

type Stream = Box<dyn Write + Send>;

/// The open streams.
#[derive(Default)]
pub(crate) struct Events {
    streams: Mutex<Vec<Stream>>,
}

impl Events {
    /// Takes a new stream after writing its response head and `first`.
    /// Returns false (and drops it) when too many are open.
    pub fn add(&self, mut stream: Stream, first: &str) -> bool {
        let mut streams = self.streams.lock().expect("events lock");
        if streams.len() >= MAX_LISTENERS {
            let _ = stream.write_all(
                b"HTTP/1.1 503 Service Unavailable\r\nContent-Type: text/plain\r\nContent-Length: 30\r\n\r\ntoo many pages are listening\r\n",
            );
            let _ = stream.flush();
            return false;
        }
        let head = "HTTP/1.1 200 OK\r\nContent-Type: text/event-stream\r\nCache-Control: no-store\r\nX-Content-Type-Options: nosniff\r\nConnection: keep-alive\r\n\r\n";
        let sent = stream
            .write_all(head.as_bytes())
            .and_then(|_| stream.write_all(frame(first).as_bytes()))
            .and_then(|_| stream.flush());
        if sent.is_ok() {
            streams.push(stream);
        }
        true
    }

    /// Sends a `scene` event with `data` (one line of JSON) to every page.
    pub fn send(&self, data: &str) {
        self.write_all(&frame(data));
    }

    /// Writes a comment: a page that has gone is dropped.
    pub fn keepalive(&self) {
        self.write_all(":\n\n");
    }

    fn write_all(&self, text: &str) {
        let mut streams = self.streams.lock().expect("events lock");
        streams.retain_mut(|s| s.write_all(text.as_bytes()).and_then(|_| s.flush()).is_ok());
    }
}

fn frame(data: &str) -> String {
    debug_assert!(!data.contains('\n'), "one line of data");
    format!("event: scene\ndata: {data}\n\n")
}
