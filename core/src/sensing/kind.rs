//! The built-in fire algorithms by name and by code: the list the command
//! line, the replay link and the C interface share. Each kind's parameter
//! table ([`AlgorithmKind::params`]) is attached in `algorithm.rs`, beside
//! the algorithms, so that this module depends on none of them.

/// A built-in algorithm's name.
///
/// The discriminants are the algorithm's stable code
/// ([`AlgorithmKind::code`]): the byte the replay link carries in its
/// `Configure` and the `RTTF_ALGORITHM_*` value of the C interface. 0 is
/// never a kind ("no algorithm" on the link); a new kind takes the next
/// free code, and no code is ever reused.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[repr(u8)]
pub enum AlgorithmKind {
    /// `dv-gate`: the evaluator's reference predictor ([`DvGate`](super::DvGate)). Code 1.
    DvGate = 1,
    /// `window`: moving-window velocity change threshold ([`Window`](super::Window)). Code 2.
    Window = 2,
    /// `predicted`: predicted displacement gated by severity ([`Predicted`](super::Predicted)). Code 3.
    Predicted = 3,
    /// `immunity`: velocity–displacement immunity box ([`Immunity`](super::Immunity)). Code 4.
    Immunity = 4,
    /// `vt-boundary`: velocity–time boundary ([`VtBoundary`](super::VtBoundary)). Code 5.
    VtBoundary = 5,
    /// `combined`: velocity–time boundary gated by the windowed velocity
    /// change ([`Combined`](super::Combined)). Code 6.
    Combined = 6,
}

impl AlgorithmKind {
    /// Every built-in, in the order of the module docs.
    pub const ALL: [AlgorithmKind; 6] = [
        AlgorithmKind::DvGate,
        AlgorithmKind::Window,
        AlgorithmKind::Predicted,
        AlgorithmKind::Immunity,
        AlgorithmKind::VtBoundary,
        AlgorithmKind::Combined,
    ];

    /// The stable code (the discriminant): 1 `dv-gate`, 2 `window`,
    /// 3 `predicted`, 4 `immunity`, 5 `vt-boundary`, 6 `combined`.
    ///
    /// ```
    /// use rttf_core::sensing::AlgorithmKind;
    /// for k in AlgorithmKind::ALL {
    ///     assert_eq!(AlgorithmKind::from_code(k.code()), Some(k));
    /// }
    /// assert_eq!(AlgorithmKind::from_code(0), None);
    /// ```
    pub const fn code(self) -> u8 {
        self as u8
    }

    /// The kind of a code, `None` for 0 and unknown codes.
    pub const fn from_code(code: u8) -> Option<Self> {
        match code {
            1 => Some(AlgorithmKind::DvGate),
            2 => Some(AlgorithmKind::Window),
            3 => Some(AlgorithmKind::Predicted),
            4 => Some(AlgorithmKind::Immunity),
            5 => Some(AlgorithmKind::VtBoundary),
            6 => Some(AlgorithmKind::Combined),
            _ => None,
        }
    }

    /// The name: `dv-gate`, `window`, `predicted`, `immunity`,
    /// `vt-boundary` or `combined`.
    pub const fn name(self) -> &'static str {
        match self {
            AlgorithmKind::DvGate => "dv-gate",
            AlgorithmKind::Window => "window",
            AlgorithmKind::Predicted => "predicted",
            AlgorithmKind::Immunity => "immunity",
            AlgorithmKind::VtBoundary => "vt-boundary",
            AlgorithmKind::Combined => "combined",
        }
    }

    /// The kind with this name (exact, lower case).
    ///
    /// ```
    /// use rttf_core::sensing::AlgorithmKind;
    /// assert_eq!(AlgorithmKind::from_name("window"), Some(AlgorithmKind::Window));
    /// assert_eq!(AlgorithmKind::from_name("Window"), None);
    /// ```
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.name() == name)
    }

    /// One line on what the algorithm does.
    pub const fn summary(self) -> &'static str {
        match self {
            AlgorithmKind::DvGate => {
                "reference predictor: dv above a gate and the travel projected over the inflation time reaches the clearance"
            }
            AlgorithmKind::Window => "velocity change over a moving window reaches a threshold",
            AlgorithmKind::Predicted => {
                "travel projected over the inflation time reaches the clearance, gated by the windowed velocity change"
            }
            AlgorithmKind::Immunity => {
                "velocity change leaves the velocity-displacement immunity box before the travel does"
            }
            AlgorithmKind::VtBoundary => {
                "velocity change since time zero crosses a floor-and-parabola velocity-time boundary"
            }
            AlgorithmKind::Combined => {
                "velocity-time boundary crossed while the velocity change over a short window reaches a severity"
            }
        }
    }
}

impl core::fmt::Display for AlgorithmKind {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.name())
    }
}
