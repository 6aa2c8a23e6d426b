//! Fire algorithms from C shared libraries: the plug-in ABI of
//! `ffi/include/rttf_algorithm.h`, loaded with `libloading`.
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

use std::ffi::{CStr, c_char, c_int, c_void};
use std::path::{Path, PathBuf};
use std::sync::Arc;

use rttf_core::sensing::{FireAlgorithm, SensingInput};

/// The ABI version this host speaks (`RTTF_ALGORITHM_ABI_VERSION`).
pub const ABI_VERSION: u32 = 1;

/// The exported symbol (`RTTF_ALGORITHM_ENTRY_SYMBOL`).
pub const ENTRY_SYMBOL: &str = "rttf_algorithm_entry";

/// `rttf_sensing_input`: rttf-core's [`SensingInput`] field for field,
/// `#[repr(C)]`, as `ffi/include/rttf.h` declares it.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CSensingInput {
    /// Sample index from time zero.
    pub step: u32,
    /// Time from time zero, s.
    pub t_s: f32,
    /// Sample period, s.
    pub period_s: f32,
    /// Conditioned deceleration, m/s^2 (positive when slowing).
    pub decel_mps2: f32,
    /// Velocity change since time zero, m/s.
    pub delta_v_mps: f32,
    /// Occupant travel since time zero, m.
    pub travel_m: f32,
    /// Events started.
    pub event: u32,
    /// 1 when a fault touched the event.
    pub degraded: u8,
}

// The layout of the header (ffi/include/rttf_algorithm.h asserts the same).
const _: () = {
    use std::mem::{align_of, offset_of, size_of};
    type I = CSensingInput;
    assert!(size_of::<I>() == 32 && align_of::<I>() == 4);
    assert!(offset_of!(I, step) == 0 && offset_of!(I, t_s) == 4 && offset_of!(I, period_s) == 8);
    assert!(offset_of!(I, decel_mps2) == 12 && offset_of!(I, delta_v_mps) == 16);
    assert!(offset_of!(I, travel_m) == 20 && offset_of!(I, event) == 24);
    assert!(offset_of!(I, degraded) == 28);
};

impl From<&SensingInput> for CSensingInput {
    /// Destructured without `..`: a field added to [`SensingInput`] breaks
    /// the build here until the ABI has it too (and its version is bumped).
    fn from(i: &SensingInput) -> Self {
        let SensingInput {
            step,
            t_s,
            period_s,
            decel_mps2,
            delta_v_mps,
            travel_m,
            event,
            degraded,
        } = *i;
        Self {
            step,
            t_s,
            period_s,
            decel_mps2,
            delta_v_mps,
            travel_m,
            event,
            degraded: u8::from(degraded),
        }
    }
}

type InitFn = unsafe extern "C" fn(*const f32, usize) -> *mut c_void;
type ResetFn = unsafe extern "C" fn(*mut c_void);
type DecideFn = unsafe extern "C" fn(*mut c_void, *const CSensingInput) -> c_int;
type DestroyFn = unsafe extern "C" fn(*mut c_void);

/// `rttf_algorithm_vtable`. Function pointers are `Option`: a NULL one is
/// a valid value, found and refused by [`Plugin::load`].
#[repr(C)]
struct VTable {
    abi_version: u32,
    name: *const c_char,
    init: Option<InitFn>,
    reset: Option<ResetFn>,
    decide: Option<DecideFn>,
    destroy: Option<DestroyFn>,
}

/// The functions of a checked vtable.
#[derive(Clone, Copy)]
struct Functions {
    init: InitFn,
    reset: ResetFn,
    decide: DecideFn,
    destroy: DestroyFn,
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
            let entry: libloading::Symbol<'_, unsafe extern "C" fn() -> *const VTable> = unsafe {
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
        let (version, name_ptr, init, reset, decide, destroy) = unsafe {
            let v = &*vtable;
            (v.abi_version, v.name, v.init, v.reset, v.decide, v.destroy)
        };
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
        let c = CSensingInput::from(input);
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
