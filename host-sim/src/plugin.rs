//! Fire algorithms from C shared libraries: the plug-in ABI of
//! `ffi/include/rttf_algorithm.h`, loaded with `libloading`. The ABI's
//! types (the vtable, `rttf_sensing_input` and its conversion from
//! [`SensingInput`]) are the C library's own, from `rttf-c-abi`; this
//! module only loads and calls.
//!
//! A library exports `const rttf_algorithm_vtable *rttf_algorithm_entry(void)`;
//! [`Plugin::load`] opens it, checks the ABI version and that every function
//! is there, and [`Plugin::instance`] builds an instance from its
//! parameters: a [`PluginAlgorithm`], which implements
//! [`FireAlgorithm`], so a C algorithm runs wherever a built-in does (in a
//! latched [`rttf_core::sensing::Sensor`], in the scorecard).
//!
//! ```no_run
//! use rttf_core::sensing::Sensor;
//! use rttf_sim::plugin::Plugin;
//! let plugin = Plugin::load("target/libwindow_plugin.so".as_ref()).unwrap();
//! let sensor = Sensor::new(plugin.instance(&[0.010, 1.0]).unwrap());
//! ```
//!
//! This module is the only one of `rttf-sim` that may use `unsafe` (calls
//! into the library); every block states why it is sound, given the ABI's
//! contract that the library honours (the header's).
#![allow(unsafe_code)]

use std::ffi::{CStr, c_void};
use std::path::{Path, PathBuf};
use std::sync::Arc;

use rttf_c_abi::{
    RTTF_ALGORITHM_ABI_VERSION, RTTF_ALGORITHM_ENTRY_SYMBOL, rttf_algorithm_decide_fn,
    rttf_algorithm_destroy_fn, rttf_algorithm_entry_fn, rttf_algorithm_init_fn,
    rttf_algorithm_reset_fn, rttf_algorithm_vtable, rttf_sensing_input,
};
use rttf_core::sensing::{FireAlgorithm, SensingInput};

/// The ABI version this host speaks (`RTTF_ALGORITHM_ABI_VERSION`).
pub const ABI_VERSION: u32 = RTTF_ALGORITHM_ABI_VERSION;

/// The exported symbol (`RTTF_ALGORITHM_ENTRY_SYMBOL`).
pub const ENTRY_SYMBOL: &str = RTTF_ALGORITHM_ENTRY_SYMBOL;

/// The functions of a checked vtable.
#[derive(Clone, Copy)]
struct Functions {
    init: rttf_algorithm_init_fn,
    reset: rttf_algorithm_reset_fn,
    decide: rttf_algorithm_decide_fn,
    destroy: rttf_algorithm_destroy_fn,
}

/// Why a plug-in cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum PluginError {
    /// No file at the path.
    #[error("{0}: no such fire-algorithm library")]
    NotFound(PathBuf),
    /// The dynamic loader refused the file.
    #[error("{path}: cannot load the library: {source}")]
    Load {
        /// The library.
        path: PathBuf,
        /// The loader's error.
        source: libloading::Error,
    },
    /// The library does not export `rttf_algorithm_entry`.
    #[error(
        "{path}: no symbol {ENTRY_SYMBOL} (is it built from ffi/include/rttf_algorithm.h?): {source}"
    )]
    MissingSymbol {
        /// The library.
        path: PathBuf,
        /// The loader's error.
        source: libloading::Error,
    },
    /// `rttf_algorithm_entry()` returned NULL.
    #[error("{0}: {ENTRY_SYMBOL}() returned NULL")]
    NullEntry(PathBuf),
    /// Another ABI version.
    #[error("{path}: plug-in ABI version {got}, this rttf-sim speaks version {ABI_VERSION}")]
    Version {
        /// The library.
        path: PathBuf,
        /// The version it declares.
        got: u32,
    },
    /// A function pointer of the vtable is NULL.
    #[error("{path}: the vtable's {function} is NULL")]
    MissingFunction {
        /// The library.
        path: PathBuf,
        /// Which one.
        function: &'static str,
    },
    /// `init` returned NULL: the plug-in refused the parameters.
    #[error("{name} ({path}): init refused the parameters {params:?}")]
    Refused {
        /// The library.
        path: PathBuf,
        /// The plug-in's name.
        name: String,
        /// What was passed.
        params: Vec<f32>,
    },
}

/// A loaded, checked plug-in library.
#[derive(Clone)]
pub struct Plugin {
    lib: Arc<libloading::Library>,
    functions: Functions,
    name: String,
    path: PathBuf,
}

impl std::fmt::Debug for Plugin {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Plugin")
            .field("name", &self.name)
            .field("path", &self.path)
            .finish_non_exhaustive()
    }
}

impl Plugin {
    /// Loads the library at `path` and checks its vtable: the symbol, the
    /// ABI version, every function.
    pub fn load(path: &Path) -> Result<Self, PluginError> {
        if !path.is_file() {
            return Err(PluginError::NotFound(path.to_path_buf()));
        }
        // A path with a separator, so the loader does not search for it.
        let abs = if path.is_absolute() {
            path.to_path_buf()
        } else {
            Path::new(".").join(path)
        };
        // SAFETY: loading runs the library's initialisers; a plug-in is
        // code the user chose to run (the ABI asks for none with effects).
        let lib =
            unsafe { libloading::Library::new(&abs) }.map_err(|source| PluginError::Load {
                path: path.to_path_buf(),
                source,
            })?;
        let vtable = {
            // SAFETY: the symbol's type is the header's:
            // `const rttf_algorithm_vtable *(*)(void)`.
            let entry: libloading::Symbol<'_, rttf_algorithm_entry_fn> = unsafe {
                lib.get(ENTRY_SYMBOL.as_bytes())
            }
            .map_err(|source| PluginError::MissingSymbol {
                path: path.to_path_buf(),
                source,
            })?;
            // SAFETY: a function of the library, no arguments (the ABI).
            unsafe { entry() }
        };
        if vtable.is_null() {
            return Err(PluginError::NullEntry(path.to_path_buf()));
        }
        // SAFETY: non-null; the ABI says it points to a static vtable that
        // lives as long as the library, which we keep loaded (`lib`).
        // Every field is plain data (`Option` of function pointers allows
        // NULL), and it is copied out before any other call.
        let rttf_algorithm_vtable {
            abi_version: version,
            name: name_ptr,
            init,
            reset,
            decide,
            destroy,
        } = unsafe { vtable.read() };
        if version != ABI_VERSION {
            return Err(PluginError::Version {
                path: path.to_path_buf(),
                got: version,
            });
        }
        let missing = |function| PluginError::MissingFunction {
            path: path.to_path_buf(),
            function,
        };
        let functions = Functions {
            init: init.ok_or_else(|| missing("init"))?,
            reset: reset.ok_or_else(|| missing("reset"))?,
            decide: decide.ok_or_else(|| missing("decide"))?,
            destroy: destroy.ok_or_else(|| missing("destroy"))?,
        };
        let name = if name_ptr.is_null() {
            path.display().to_string()
        } else {
            // SAFETY: non-null; a static NUL-terminated string (the ABI).
            unsafe { CStr::from_ptr(name_ptr) }
                .to_string_lossy()
                .into_owned()
        };
        Ok(Self {
            lib: Arc::new(lib),
            functions,
            name,
            path: path.to_path_buf(),
        })
    }

    /// The plug-in's name (`vtable->name`).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The library's path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// A new instance from `params` (SI, the plug-in's order; empty for
    /// its defaults).
    pub fn instance(&self, params: &[f32]) -> Result<PluginAlgorithm, PluginError> {
        // SAFETY: `init` is the library's, which is loaded; the pointer and
        // length describe `params`, readable for the call (the ABI reads
        // at most `n` floats and keeps no pointer to them).
        let handle = unsafe { (self.functions.init)(params.as_ptr(), params.len()) };
        if handle.is_null() {
            return Err(PluginError::Refused {
                path: self.path.clone(),
                name: self.name.clone(),
                params: params.to_vec(),
            });
        }
        Ok(PluginAlgorithm {
            handle,
            functions: self.functions,
            _lib: Arc::clone(&self.lib),
        })
    }
}

/// One instance of a plug-in algorithm: a [`FireAlgorithm`]. It keeps the
/// library loaded and destroys the instance when dropped. Not `Send`: a
/// C library may keep per-thread state; build one instance per thread.
pub struct PluginAlgorithm {
    handle: *mut c_void,
    functions: Functions,
    _lib: Arc<libloading::Library>,
}

impl std::fmt::Debug for PluginAlgorithm {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PluginAlgorithm")
            .field("handle", &self.handle)
            .finish_non_exhaustive()
    }
}

impl FireAlgorithm for PluginAlgorithm {
    fn reset(&mut self) {
        // SAFETY: `handle` came from this library's `init` and is not yet
        // destroyed; `&mut self` keeps calls on it from overlapping.
        unsafe { (self.functions.reset)(self.handle) }
    }

    fn decide(&mut self, input: &SensingInput) -> bool {
        let c = rttf_sensing_input::from(input);
        // SAFETY: as in `reset`; `&raw const c` is a valid input for the
        // call, which keeps no pointer to it (the ABI).
        unsafe { (self.functions.decide)(self.handle, &raw const c) != 0 }
    }
}

impl Drop for PluginAlgorithm {
    fn drop(&mut self) {
        // SAFETY: `handle` came from `init`, is destroyed once (here), and
        // the library is still loaded (`_lib` drops after this).
        unsafe { (self.functions.destroy)(self.handle) }
    }
}

/// Splits `PATH.so[:v1,v2,...]` into the path and the parameters (SI
/// numbers), as `--algorithm-lib` takes it. A `:` is read as the start of
/// the parameters only when what follows is a comma-separated list of
/// numbers (so a path with a colon still loads).
pub fn parse_lib_spec(spec: &str) -> Result<(PathBuf, Vec<f32>), String> {
    if let Some((path, rest)) = spec.rsplit_once(':') {
        let values: Result<Vec<f32>, _> = rest
            .split(',')
            .map(str::trim)
            .filter(|s| !s.is_empty())
            .map(str::parse::<f32>)
            .collect();
        if let Ok(values) = values {
            return Ok((PathBuf::from(path), values));
        }
        if Path::new(spec).exists() {
            return Ok((PathBuf::from(spec), Vec::new()));
        }
        return Err(format!(
            "{spec}: parameters after ':' are numbers separated by commas (SI units)"
        ));
    }
    Ok((PathBuf::from(spec), Vec::new()))
}
