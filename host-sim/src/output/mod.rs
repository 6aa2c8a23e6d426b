//! What the host writes that several commands and the scorecard share:
//! the pulse files ([`pulse_file`]: CSV, ISO-MME, EV5) and the model
//! parameters recorded in them ([`model_spec`]).

pub mod model_spec;
pub mod pulse_file;

pub use model_spec::{ModelSpec, build_model, flag_of};
pub use pulse_file::{time_text, write_csv, write_pulse};
