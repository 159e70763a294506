//! `crash web -o DIR`: the page as a static site that computes in the
//! browser (docs/web.md). The engine (crash-wasm built by
//! `scripts/web/build.sh`) is read from a folder at run time, so that the
//! default build of `crash` needs neither the wasm target nor its tools.

use super::{write_bytes, write_file, Failure};
use base64::Engine as _;
use std::path::{Path, PathBuf};

/// The files of the built engine (wasm-bindgen's names for crash-wasm).
const GLUE: &str = "crash_wasm.js";
const MODULE: &str = "crash_wasm_bg.wasm";

pub(crate) fn web(output: &str, engine: Option<&str>) -> Result<(), Failure> {
    let dir = engine_dir(engine)?;
    let (glue, module) = read_engine(&dir)?;
    let out = Path::new(output);
    std::fs::create_dir_all(out.join("examples"))
        .map_err(|e| Failure::Other(format!("cannot create {}: {e}", out.join("examples").display())))?;
    let path = |name: &str| out.join(name).display().to_string();
    write_file(&path("index.html"), &crash_serve::api::static_page())?;
    write_file(&path("engine.js"), &engine_script(&glue, &module))?;
    // The module as a file too, for whoever wants it on its own; the page
    // reads the copy in engine.js.
    write_bytes(&path(MODULE), &module)?;
    for (name, text) in crash_serve::api::EXAMPLES {
        write_file(&path(&format!("examples/{name}")), text)?;
    }
    let _ = crate::commands::report::wrote(
        &format!(
            "the static site (index.html, engine.js, {MODULE} of {} bytes, {} examples); open index.html in a browser",
            module.len(),
            crash_serve::api::EXAMPLES.len()
        ),
        output,
    );
    Ok(())
}

/// wasm-bindgen's no-modules glue inside a function, so that the page can
/// also hand its source to the Monte Carlo worker (`crashEngine.toString()`),
/// and the module base64 (a page from file:// can load a script, but not
/// fetch a file).
fn engine_script(glue: &str, module: &[u8]) -> String {
    format!(
        "// crash web: the engine of the page (crates/crash-wasm; docs/web.md).\n\
         function crashEngine() {{\n{glue}\nreturn wasm_bindgen;\n}}\n\
         var CRASH_WASM = \"{}\";\n",
        base64::engine::general_purpose::STANDARD.encode(module)
    )
}

/// The engine's folder: `--engine`, else `CRASH_WEB_ENGINE`, else
/// `web-engine` in the target directory of this binary (where
/// `scripts/web/build.sh` puts it).
fn engine_dir(given: Option<&str>) -> Result<PathBuf, Failure> {
    if let Some(d) = given {
        return Ok(PathBuf::from(d));
    }
    if let Some(d) = std::env::var_os("CRASH_WEB_ENGINE") {
        return Ok(PathBuf::from(d));
    }
    let exe = std::env::current_exe().ok();
    // target/debug/crash → target/web-engine
    let candidates: Vec<PathBuf> = exe
        .iter()
        .filter_map(|e| e.parent())
        .flat_map(|bin| [bin.join("web-engine"), bin.join("../web-engine")])
        .collect();
    candidates
        .iter()
        .find(|d| d.join(GLUE).is_file() && d.join(MODULE).is_file())
        .cloned()
        .ok_or_else(|| {
            let looked: Vec<String> = candidates.iter().map(|d| d.display().to_string()).collect();
            Failure::Other(format!(
                "crash web needs the WebAssembly engine ({GLUE} and {MODULE}), which the default build leaves out; \
                 build it with scripts/web/build.sh (the wasm32-unknown-unknown target, wasm-bindgen-cli and \
                 wasm-opt; docs/web.md) and give its folder with --engine DIR or CRASH_WEB_ENGINE \
                 (looked in: {})",
                looked.join(", ")
            ))
        })
}

/// The glue and the module, checked to be what scripts/web/build.sh writes.
fn read_engine(dir: &Path) -> Result<(String, Vec<u8>), Failure> {
    let read = |name: &str| {
        let p = dir.join(name);
        std::fs::read(&p).map_err(|e| {
            Failure::Other(format!(
                "engine {}: cannot read it ({e}); build it with scripts/web/build.sh",
                p.display()
            ))
        })
    };
    let module = read(MODULE)?;
    if !module.starts_with(b"\0asm") {
        return Err(Failure::Other(format!(
            "engine {}: not a WebAssembly module (it must start with \\0asm); build it with scripts/web/build.sh",
            dir.join(MODULE).display()
        )));
    }
    let glue = String::from_utf8(read(GLUE)?).ok().filter(|g| g.contains("wasm_bindgen")).ok_or_else(|| {
        Failure::Other(format!(
            "engine {}: not wasm-bindgen's no-modules glue (it must be UTF-8 and define wasm_bindgen); build it with scripts/web/build.sh",
            dir.join(GLUE).display()
        ))
    })?;
    Ok((glue, module))
}
