//! One module per subcommand of `rttf-sim`.

pub mod batch;
pub mod calibrate;
pub mod check;
pub mod evaluate;
pub mod fit;
pub mod matrix;
pub mod occupant;
pub mod replay;
pub mod report;
pub mod ridedown;
pub mod scale;
pub mod score;
pub mod sensitivity;
pub mod synth;
pub mod v2v;
