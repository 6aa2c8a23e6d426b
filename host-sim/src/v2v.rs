//! The two-vehicle crash's report (`rttf-sim v2v`, docs/cli.md): what the
//! command fills from the series solution of `rttf_core::models::V2v` and
//! prints, and the review page (`review::v2v`) draws. SI units; the JSON
//! keys are a contract.

use serde::Serialize;

/// One clearance of one vehicle.
#[derive(Debug, Serialize)]
pub struct ClearanceReport {
    /// Clearance, m.
    pub clearance_m: f64,
    /// Time the occupant's free travel reaches it, s.
    pub t_clearance_s: Option<f64>,
    /// Required time to fire, s.
    pub rttf_s: Option<f64>,
}

/// One vehicle.
#[derive(Debug, Serialize)]
pub struct VehicleReport {
    /// Mass, kg.
    pub mass_kg: f64,
    /// Front damping ratio z.
    pub damping_ratio: f64,
    /// Front natural frequency, Hz.
    pub frequency_hz: f64,
    /// The front's restitution against a rigid barrier (its Kelvin
    /// element's `e`), to hold beside its barrier test's.
    pub barrier_restitution: Option<f64>,
    /// Velocity change, m/s.
    pub delta_v_mps: f64,
    /// Peak deceleration, m/s^2.
    pub peak_decel_mps2: f64,
    /// Time of the peak, s.
    pub t_peak_s: f64,
    /// Structural crush at maximum approach, m.
    pub crush_m: f64,
    /// Share of the approach.
    pub crush_share: f64,
    /// Energy absorbed up to maximum approach, J.
    pub energy_j: f64,
    /// Equivalent barrier speed, m/s.
    pub ebs_mps: f64,
    /// RTTF per clearance.
    pub clearances: Vec<ClearanceReport>,
}

/// The resultant-Kelvin approximation.
#[derive(Debug, Serialize)]
pub struct ResultantReport {
    /// Its restitution.
    pub restitution: f64,
    /// Minus the series solution's.
    pub restitution_error: f64,
    /// Its dv per vehicle, m/s.
    pub delta_v_mps: [f64; 2],
    /// Minus the series solution's, m/s.
    pub delta_v_error_mps: [f64; 2],
}

/// The `v2v` report (SI units; JSON keys are a contract).
#[derive(Debug, Serialize)]
pub struct V2vReport {
    /// Closing speed, m/s.
    pub closing_speed_mps: f64,
    /// Coefficient of restitution.
    pub restitution: f64,
    /// Separation time, s.
    pub t_separation_s: f64,
    /// Maximum approach, m.
    pub max_approach_m: f64,
    /// Its time, s.
    pub t_max_approach_s: f64,
    /// The two vehicles.
    pub vehicles: [VehicleReport; 2],
    /// The resultant single Kelvin element, if underdamped.
    pub resultant: Option<ResultantReport>,
}
