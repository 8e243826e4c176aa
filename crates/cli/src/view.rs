//! `blobtree view`: the live preview in the browser.

use std::net::IpAddr;
use std::path::PathBuf;

/// Options of `blobtree view`.
#[derive(clap::Args)]
pub(crate) struct Args {
    /// Scene file (.ron, .json, or a POV-Ray .pov), or builtin:NAME (default, forest, forest-flat); the built-in default scene when absent.
    scene: Option<PathBuf>,
    /// Port to listen on (0: any free one).
    #[arg(long, default_value_t = 8080)]
    port: u16,
    /// Address to listen on. Only this machine can reach 127.0.0.1; for a
    /// preview on another machine, forward the port with `ssh -L` instead
    /// of listening wider.
    #[arg(long, default_value = "127.0.0.1")]
    host: IpAddr,
    /// Open the page in the default browser.
    #[arg(long)]
    open: bool,
}

pub(crate) fn run(a: Args, include_paths: Vec<PathBuf>) -> anyhow::Result<()> {
    let preview = blobtree_view::Preview::start(blobtree_view::ViewOptions {
        scene: a.scene,
        include_paths,
        host: a.host,
        port: a.port,
    })?;
    say!("blobtree view: open {}", preview.url());
    say!("(Ctrl-C stops it; the page draws again each time the scene is saved)");
    if a.open {
        open(preview.url());
    }
    preview.wait();
    Ok(())
}

/// Opens `url` in the user's browser; a failure only says so.
fn open(url: &str) {
    let program = if cfg!(target_os = "macos") {
        "open"
    } else if cfg!(windows) {
        "explorer"
    } else {
        "xdg-open"
    };
    if let Err(e) = std::process::Command::new(program)
        .arg(url)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
    {
        eprintln!("warning: cannot run {program} to open the page ({e}): open it by hand");
    }
}
