//! `crash serve`: a local web application to edit a case and watch the
//! reconstruction, its warnings and its diagrams update as you type.
//!
//! One self-contained page (`GET /`, no resource from the network) and a
//! small JSON API that it calls ([`api`]): `POST /api/run`,
//! `/api/compare`, `/api/mc`, `/api/sensitivity`, `/api/refine` and `/api/report`, each
//! with the case's TOML text as the body, `/api/batch` with a CSV of cases,
//! and the progress and cancellation of a Monte Carlo run. The server is synchronous ([`tiny_http`]), listens on the
//! loopback interface only, serves requests on a few worker threads, refuses
//! bodies over [`ServeOptions::max_body`] and writes no file but the two
//! temporary files of a batch (removed when it is answered).
//!
//! Without the default `server` feature only [`api`] is built (no HTTP, no
//! batch): crash-wasm calls it in the browser, so the page gets the same
//! answers from the WebAssembly module as from the server (docs/web.md).
#![forbid(unsafe_code)]

pub mod api;

use std::net::SocketAddr;
#[cfg(feature = "server")]
use std::panic::{catch_unwind, AssertUnwindSafe};
#[cfg(feature = "server")]
use std::sync::Arc;

#[cfg(feature = "server")]
use api::Reply;

/// Settings of the server.
#[derive(Clone, Debug)]
pub struct ServeOptions {
    /// Largest request body accepted, in bytes; larger ones get 413.
    pub max_body: usize,
    /// Largest number of Monte Carlo samples one `/api/mc` request may ask.
    pub max_samples: u64,
    /// Worker threads answering requests (at least 1).
    pub threads: usize,
}

impl Default for ServeOptions {
    fn default() -> ServeOptions {
        ServeOptions {
            max_body: 1 << 20,
            max_samples: 200_000,
            threads: 4,
        }
    }
}

/// Why the server could not start.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// Only a loopback address (127.0.0.1, ::1) is served.
    #[error("{0}: crash serve listens on the loopback interface only (127.0.0.1 or ::1)")]
    NotLoopback(SocketAddr),
    /// The address could not be bound (port in use, …).
    #[error("cannot listen on {addr}: {message}")]
    Bind { addr: SocketAddr, message: String },
}

/// A bound server, not yet answering: [`Server::local_addr`] gives the port
/// when bound to port 0, [`Server::run`] serves.
#[cfg(feature = "server")]
pub struct Server {
    http: Arc<tiny_http::Server>,
    addr: SocketAddr,
    opts: Arc<ServeOptions>,
    page: Arc<String>,
}

#[cfg(feature = "server")]
impl Server {
    /// Bind `addr`, which must be a loopback address.
    pub fn bind(addr: SocketAddr, opts: ServeOptions) -> Result<Server, Error> {
        if !addr.ip().is_loopback() {
            return Err(Error::NotLoopback(addr));
        }
        let http = tiny_http::Server::http(addr).map_err(|e| Error::Bind {
            addr,
            message: e.to_string(),
        })?;
        let addr = http.server_addr().to_ip().unwrap_or(addr);
        Ok(Server {
            http: Arc::new(http),
            addr,
            opts: Arc::new(opts),
            page: Arc::new(api::page()),
        })
    }

    /// The address bound (with the port chosen when 0 was asked).
    pub fn local_addr(&self) -> SocketAddr {
        self.addr
    }

    /// Answer requests until the process ends (blocking).
    pub fn run(self) -> Result<(), Error> {
        let threads = self.opts.threads.max(1);
        let workers: Vec<_> = (0..threads)
            .map(|i| {
                let http = Arc::clone(&self.http);
                let opts = Arc::clone(&self.opts);
                let page = Arc::clone(&self.page);
                std::thread::Builder::new()
                    .name(format!("crash-serve-{i}"))
                    .spawn(move || worker(&http, &opts, &page))
            })
            .collect();
        for w in workers.into_iter().flatten() {
            let _ = w.join();
        }
        Ok(())
    }
}

/// Serve the application on `addr` (a loopback address; port 0 picks a free
/// port) until the process ends. Prints the address to open on standard
/// error.
#[cfg(feature = "server")]
pub fn serve(addr: SocketAddr, opts: ServeOptions) -> Result<(), Error> {
    let server = Server::bind(addr, opts)?;
    eprintln!("crash serve: open http://{}/ (Ctrl-C to stop)", server.local_addr());
    server.run()
}

#[cfg(feature = "server")]
fn worker(http: &tiny_http::Server, opts: &ServeOptions, page: &str) {
    loop {
        let request = match http.recv() {
            Ok(r) => r,
            Err(_) => continue,
        };
        answer(request, opts, page);
    }
}

/// Read one request, answer it; a panic in the handler becomes a 500.
#[cfg(feature = "server")]
fn answer(mut request: tiny_http::Request, opts: &ServeOptions, page: &str) {
    let reply = match read(&mut request, opts) {
        Err(reply) => reply,
        Ok(body) => {
            let method = request.method().as_str().to_string();
            let url = request.url().to_string();
            let host = request
                .headers()
                .iter()
                .find(|h| h.field.equiv("Host"))
                .map(|h| h.value.as_str().to_string());
            catch_unwind(AssertUnwindSafe(|| {
                api::handle(&method, &url, host.as_deref(), &body, opts, page)
            }))
            .unwrap_or_else(|_| Reply::error(500, "internal error while answering this request (the server goes on)"))
        }
    };
    let _ = request.respond(reply.into_response());
}

/// The body, or the reply refusing it (too large, unreadable).
#[cfg(feature = "server")]
fn read(request: &mut tiny_http::Request, opts: &ServeOptions) -> Result<Vec<u8>, Reply> {
    use std::io::Read;
    let too_large = || {
        Reply::error(
            413,
            &format!(
                "the request body is larger than the limit of {} bytes (a case file is a few kB)",
                opts.max_body
            ),
        )
    };
    if request.body_length().is_some_and(|n| n > opts.max_body) {
        return Err(too_large());
    }
    let mut body = Vec::new();
    let limit = opts.max_body as u64 + 1;
    match request.as_reader().take(limit).read_to_end(&mut body) {
        Ok(_) if body.len() > opts.max_body => Err(too_large()),
        Ok(_) => Ok(body),
        Err(e) => Err(Reply::error(400, &format!("cannot read the request body: {e}"))),
    }
}
