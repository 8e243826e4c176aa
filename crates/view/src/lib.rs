//! # blobtree-view
//!
//! `blobtree view`: a live preview of a scene in the browser. A small HTTP
//! server on 127.0.0.1 serves one page (our own HTML and JavaScript), its
//! API and an event stream. The scene's files are watched; each save reads
//! the scene again and tells every page, which then asks for its picture
//! anew: a coarse pass at once, then the full size, then more samples,
//! each cancelled as soon as the view or the scene changes.
//!
//! ```no_run
//! use blobtree_view::{Preview, ViewOptions};
//!
//! let preview = Preview::start(ViewOptions {
//!     scene: Some("data/scenes/blobs_N1000.ron".into()),
//!     ..ViewOptions::default()
//! })?;
//! println!("open {}", preview.url());
//! preview.wait();
//! # Ok::<(), blobtree_view::ViewError>(())
//! ```

mod api;
mod events;
mod http;
mod source;
mod views;
mod watch;

pub use source::POV_FRAMES;
pub use views::VIEWS;

use events::Events;
use http::Gate;
use source::{LoadError, Loaded, Origin};
use std::collections::HashMap;
use std::net::{IpAddr, Ipv4Addr, SocketAddr};
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::sync::{mpsc, Arc, Mutex};
use std::thread::JoinHandle;
use std::time::Instant;

/// Threads answering requests. A render holds one while it runs; the event
/// streams do not (they leave the pool once their head is written).
const WORKERS: usize = 8;

/// What to preview and where to listen.
#[derive(Clone, Debug)]
pub struct ViewOptions {
    /// A scene file (.ron, .json, .pov) or `builtin:NAME`; the built-in
    /// default scene when absent.
    pub scene: Option<PathBuf>,
    /// Folders searched for a .pov scene's `#include` files.
    pub include_paths: Vec<PathBuf>,
    /// The address to listen on: 127.0.0.1 unless the user says otherwise.
    pub host: IpAddr,
    /// The port; 0 picks a free one.
    pub port: u16,
}

impl Default for ViewOptions {
    fn default() -> Self {
        ViewOptions {
            scene: None,
            include_paths: Vec::new(),
            host: IpAddr::V4(Ipv4Addr::LOCALHOST),
            port: 8080,
        }
    }
}

/// Why the preview could not start.
#[derive(Debug, thiserror::Error)]
pub enum ViewError {
    /// The scene named does not exist.
    #[error("{0}")]
    Scene(String),
    /// The address could not be listened on.
    #[error("cannot listen on {addr}: {message}")]
    Listen {
        /// The address.
        addr: SocketAddr,
        /// Why.
        message: String,
    },
    /// The file watcher or the random token could not be set up.
    #[error("cannot start the preview: {0}")]
    Start(String),
}

/// The last good read of the scene.
#[derive(Clone)]
struct Good {
    loaded: Arc<Loaded>,
    /// Counts good reads: a render of an older one is out of date.
    generation: u64,
}

/// The scene as the page sees it.
struct State {
    good: Option<Good>,
    /// The last read's error, shown until a read succeeds.
    error: Option<LoadError>,
    /// Reads so far, good or not.
    reads: u64,
    /// The files watched: the scene, its includes, an erring file.
    files: Vec<PathBuf>,
    /// The last read's milliseconds.
    read_ms: f64,
}

/// One frame of the good scene, ready to trace.
struct Frame {
    scene: blobtree_scene::Scene,
    tracer: blobtree_trace::Tracer,
    shading: blobtree_trace::Shading,
}

/// The last thing of one kind that was made, under the key it was made for.
type Cached<K, T> = Mutex<Option<(K, Arc<T>)>>;

/// What the request threads share.
struct Shared {
    origin: Origin,
    gate: Gate,
    state: Mutex<State>,
    /// The good scene's generation, read by every render's stop test.
    generation: AtomicU64,
    /// The last frame traced: (generation, frame number).
    frame: Cached<(u64, u64), Frame>,
    /// The last mesh made: (generation, frame number, resolution).
    mesh: Cached<(u64, u64, u32), blobtree_mesh::RayChecker<'static>>,
    /// Each page's render in progress, cancelled by its next request.
    pages: Mutex<HashMap<String, Arc<AtomicBool>>>,
    /// One render at a time: each uses every core.
    render: Mutex<()>,
    /// Requests waiting for `render`.
    waiting: AtomicUsize,
    events: Events,
    /// The parse in progress, cancelled by a newer save.
    parse: Mutex<blobtree_scene::PovCancel>,
    stopping: AtomicBool,
}

/// A running preview.
pub struct Preview {
    shared: Arc<Shared>,
    server: Arc<tiny_http::Server>,
    threads: Vec<JoinHandle<()>>,
    stop_keepalive: Option<mpsc::Sender<()>>,
    url: String,
}

impl Preview {
    /// Reads the scene, starts watching its files and listens. A scene
    /// that does not read is no reason to stop: the page shows its error
    /// until the file is fixed. A file that does not exist is.
    pub fn start(options: ViewOptions) -> Result<Preview, ViewError> {
        let origin = Origin::new(options.scene.as_deref(), &options.include_paths)
            .map_err(ViewError::Scene)?;
        let addr = SocketAddr::new(options.host, options.port);
        let server = tiny_http::Server::http(addr).map_err(|e| ViewError::Listen {
            addr,
            message: e.to_string(),
        })?;
        let port = server
            .server_addr()
            .to_ip()
            .map_or(options.port, |a| a.port());
        let mut bytes = [0u8; 16];
        getrandom::fill(&mut bytes).map_err(|e| ViewError::Start(e.to_string()))?;
        let token: String = bytes.iter().map(|b| format!("{b:02x}")).collect();
        let shared = Arc::new(Shared {
            origin,
            gate: Gate {
                token: token.clone(),
                port,
                host: options.host,
            },
            state: Mutex::new(State {
                good: None,
                error: None,
                reads: 0,
                files: Vec::new(),
                read_ms: 0.0,
            }),
            generation: AtomicU64::new(0),
            frame: Mutex::new(None),
            mesh: Mutex::new(None),
            pages: Mutex::new(HashMap::new()),
            render: Mutex::new(()),
            waiting: AtomicUsize::new(0),
            events: Events::default(),
            parse: Mutex::new(blobtree_scene::PovCancel::new()),
            stopping: AtomicBool::new(false),
        });
        let watch = Arc::new(watch::Watch::new().map_err(|e| ViewError::Start(e.to_string()))?);
        shared.read(&watch);
        let server = Arc::new(server);
        let mut threads = Vec::new();
        for _ in 0..WORKERS {
            let (server, shared) = (server.clone(), shared.clone());
            threads.push(std::thread::spawn(move || {
                while let Ok(rq) = server.recv() {
                    if shared.stopping.load(Ordering::Relaxed) {
                        break;
                    }
                    api::answer(&shared, rq);
                }
            }));
        }
        threads.push(reader(shared.clone(), watch));
        let (stop_keepalive, stopped) = mpsc::channel::<()>();
        let s = shared.clone();
        threads.push(std::thread::spawn(move || {
            while let Err(mpsc::RecvTimeoutError::Timeout) = stopped.recv_timeout(events::KEEPALIVE)
            {
                s.events.keepalive();
            }
        }));
        let shown = match options.host {
            IpAddr::V6(ip) => format!("[{ip}]"),
            IpAddr::V4(ip) if ip.is_unspecified() => "127.0.0.1".into(),
            IpAddr::V4(ip) => ip.to_string(),
        };
        Ok(Preview {
            shared,
            server,
            threads,
            stop_keepalive: Some(stop_keepalive),
            url: format!("http://{shown}:{port}/?token={token}"),
        })
    }

    /// The page's address, token included.
    pub fn url(&self) -> &str {
        &self.url
    }

    /// The port listened on.
    pub fn port(&self) -> u16 {
        self.shared.gate.port
    }

    /// Serves until the process ends.
    pub fn wait(mut self) {
        for t in self.threads.drain(..) {
            let _ = t.join();
        }
    }

    /// Stops serving and waits for the threads (renders are cancelled).
    pub fn stop(mut self) {
        self.shut();
    }

    fn shut(&mut self) {
        self.shared.stopping.store(true, Ordering::Relaxed);
        self.stop_keepalive.take();
        for _ in 0..WORKERS {
            self.server.unblock();
        }
        // The reader thread ends with the watcher; it is left to the process.
        let reader = self.threads.len().saturating_sub(2);
        for (i, t) in self.threads.drain(..).enumerate() {
            if i != reader {
                let _ = t.join();
            }
        }
    }
}

impl Drop for Preview {
    fn drop(&mut self) {
        if !self.threads.is_empty() {
            self.shut();
        }
    }
}

/// The thread that reads the scene again after each save; a save during a
/// parse cancels it (the reading after it starts at once).
fn reader(shared: Arc<Shared>, watch: Arc<watch::Watch>) -> JoinHandle<()> {
    let (tx, rx) = mpsc::channel::<()>();
    let w = watch.clone();
    let s = shared.clone();
    // The watcher's own thread hears saves, even while a parse runs.
    std::thread::spawn(move || {
        while w.next_save().is_some() {
            if s.stopping.load(Ordering::Relaxed) {
                break;
            }
            s.parse.lock().expect("parse lock").cancel();
            if tx.send(()).is_err() {
                break;
            }
        }
    });
    std::thread::spawn(move || {
        while rx.recv().is_ok() {
            // Saves that came meanwhile are one reading.
            while rx.try_recv().is_ok() {}
            if shared.stopping.load(Ordering::Relaxed) {
                break;
            }
            shared.read(&watch);
        }
    })
}

impl Shared {
    /// Reads the scene, records the result, watches its files and tells
    /// the pages.
    fn read(&self, watch: &watch::Watch) {
        let cancel = blobtree_scene::PovCancel::new();
        *self.parse.lock().expect("parse lock") = cancel.clone();
        let start = Instant::now();
        let (result, files) = self.origin.load(&cancel);
        // A parse cut short by a newer save is not shown: that save's
        // reading follows at once.
        if cancel.is_cancelled() && result.is_err() {
            return;
        }
        watch.set(&files);
        let mut st = self.state.lock().expect("state lock");
        st.reads += 1;
        st.read_ms = start.elapsed().as_secs_f64() * 1e3;
        st.files = files;
        match result {
            Ok(loaded) => {
                let generation = st.good.as_ref().map_or(1, |g| g.generation + 1);
                st.good = Some(Good {
                    loaded: Arc::new(loaded),
                    generation,
                });
                st.error = None;
                self.generation.store(generation, Ordering::Relaxed);
            }
            Err(e) => st.error = Some(e),
        }
        let json = api::state_json(self, &st);
        drop(st);
        self.events.send(&json);
    }
}
