//! Which channel of a crash test is the vehicle pulse: one rule for every
//! format that lists many channels (NHTSA EV5 and its per-curve TSV files,
//! ISO-MME).
//!
//! A sensing engineer wants the pulse the occupant compartment sees, as
//! near the vehicle's centre of gravity as the test has it. In order:
//!
//! 1. [`Place::VehicleCg`]: a vehicle CG accelerometer (EV5 attachment
//!    `VECG`; ISO-MME location `VEHC` with fine location `CG`).
//! 2. [`Place::RearSeatCrossmember`]: the rear-seat crossmember (EV5
//!    `FLLR`, `FLRR`, or a description with "REAR SEAT" and
//!    "CROSSMEMBER"), where NHTSA's NCAP tests carry the vehicle pulse when
//!    there is no CG channel.
//! 3. [`Place::OccupantCompartment`]: other occupant-compartment structure:
//!    sill, B-pillar, floor, seat, tunnel, crossmember (EV5 descriptions;
//!    ISO-MME locations `SILL`, `BPIL`, `FLOR`, `SEAT`, `SEBE`, `TUNL`,
//!    `CRMB`, or `VEHC` elsewhere than the CG).
//!
//! Only x-axis accelerometers on the vehicle structure qualify: never a
//! dummy's channel, a load cell, or a crush-zone channel (engine, bumper,
//! radiator, brake, front rail), whatever its name says. Within a place,
//! primary sensors come before redundant ones, then left before right, then
//! file order: NHTSA's Camry NCAP test 10146 gives curve 093, the left rear
//! seat crossmember X (primary).
//!
//! When nothing qualifies the reader's error lists the acceleration
//! channels on the vehicle structure, one per line with their descriptions,
//! for `--channel`.

pub use crate::pulse::Place;

/// The rule in one line, for messages.
pub const RULE: &str = "vehicle CG X, else rear-seat crossmember X, else sill, B-pillar, floor or seat X; \
                        never a dummy, load cell or crush-zone channel";

/// Side of the vehicle, from a code or description.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Side {
    /// Left.
    Left,
    /// Right.
    Right,
    /// Not stated (or the centre line).
    Unstated,
}

/// What a reader knows of one channel, in the rule's terms.
#[derive(Clone, Debug, PartialEq, Eq)]
#[allow(clippy::struct_excessive_bools)] // independent facts, not a state machine
pub struct ChannelFacts {
    /// An accelerometer (not a load cell, displacement, ...).
    pub acceleration: bool,
    /// Measures along the vehicle x axis.
    pub x_axis: bool,
    /// On a dummy or occupant, not on the vehicle structure.
    pub occupant: bool,
    /// A redundant sensor (EV5 `CHSTAT` `R`).
    pub redundant: bool,
    /// Location words, upper case: codes and description words
    /// (`["FLLR", "LEFT", "REAR", "SEAT", "CROSSMEMBER", "X"]`).
    pub words: Vec<String>,
    /// The ISO-MME main location (`VEHC`, `SILL`, ...) and fine location 1
    /// (`CG`, `LE`, ...), when the channel has an ISO code.
    pub iso_location: Option<(String, String)>,
}

/// Words of a description, upper case, split at anything not alphanumeric.
pub fn words(text: &str) -> Vec<String> {
    text.split(|c: char| !c.is_ascii_alphanumeric())
        .filter(|w| !w.is_empty())
        .map(str::to_ascii_uppercase)
        .collect()
}

/// ISO 13499 main locations on a dummy (body regions), for
/// [`iso_on_dummy`].
const DUMMY_REGIONS: [&str; 24] = [
    "HEAD", "NECK", "NECU", "NECL", "CHST", "THSP", "THOR", "LUSP", "PELV", "ABDO", "ILAC", "ACTB",
    "FEMR", "KNEE", "TIBI", "ANKL", "FOOT", "SHLD", "CLAV", "UARM", "LARM", "SPIN", "HAND", "ELBW",
];

/// Whether an ISO 13499 main location is a dummy's body region.
pub fn iso_on_dummy(main_location: &str) -> bool {
    DUMMY_REGIONS.contains(&main_location)
}

const CRUSH_ZONE: [&str; 9] = [
    "ENGINE", "ENGN", "BUMPER", "BMPR", "RADIATOR", "RADI", "BRAKE", "RAIL", "CRUSH",
];
const COMPARTMENT: [&str; 12] = [
    "SILL",
    "PILLAR",
    "BPIL",
    "FLOOR",
    "FLOR",
    "SEAT",
    "SEBE",
    "TUNNEL",
    "TUNL",
    "CROSSMEMBER",
    "CRMB",
    "VEHC",
];

impl ChannelFacts {
    fn has(&self, w: &str) -> bool {
        self.words.iter().any(|x| x == w)
    }

    /// Where the rule places this channel, `None` when it never qualifies.
    pub fn place(&self) -> Option<Place> {
        if !self.acceleration || !self.x_axis || self.occupant {
            return None;
        }
        if CRUSH_ZONE.iter().any(|w| self.has(w)) {
            return None;
        }
        if let Some((main, fine)) = &self.iso_location {
            return match main.as_str() {
                "VEHC" if fine == "CG" => Some(Place::VehicleCg),
                m if COMPARTMENT.contains(&m) => Some(Place::OccupantCompartment),
                _ => None,
            };
        }
        if self.has("VECG") || (self.has("CG") && self.has("VEHICLE")) {
            return Some(Place::VehicleCg);
        }
        if self.has("FLLR")
            || self.has("FLRR")
            || (self.has("REAR") && self.has("SEAT") && self.has("CROSSMEMBER"))
        {
            return Some(Place::RearSeatCrossmember);
        }
        COMPARTMENT
            .iter()
            .any(|w| self.has(w))
            .then_some(Place::OccupantCompartment)
    }

    /// The side, from `LEFT`/`RIGHT`, NHTSA's `..L.`/`..R.` crossmember
    /// codes or ISO-MME's `LE`/`RI` fine locations.
    pub fn side(&self) -> Side {
        let fine = self.iso_location.as_ref().map(|(_, f)| f.as_str());
        if self.has("LEFT") || self.has("FLLR") || fine == Some("LE") {
            Side::Left
        } else if self.has("RIGHT") || self.has("FLRR") || fine == Some("RI") {
            Side::Right
        } else {
            Side::Unstated
        }
    }

    /// An acceleration channel on the vehicle structure (listed when
    /// nothing qualifies).
    pub fn is_structure_acceleration(&self) -> bool {
        self.acceleration && !self.occupant
    }
}

/// The channel the rule chooses among `channels` (in file order): its index
/// and place, or `None` when none qualifies.
pub fn choose(channels: &[ChannelFacts]) -> Option<(usize, Place)> {
    channels
        .iter()
        .enumerate()
        .filter_map(|(i, c)| c.place().map(|p| ((p, c.redundant, c.side(), i), p)))
        .min_by_key(|(key, _)| *key)
        .map(|((_, _, _, i), p)| (i, p))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ev5(att: &str, desc: &str, redundant: bool) -> ChannelFacts {
        let mut w = words(att);
        w.extend(words(desc));
        ChannelFacts {
            acceleration: true,
            x_axis: true,
            occupant: false,
            redundant,
            words: w,
            iso_location: None,
        }
    }

    #[test]
    fn camry_ncap_takes_the_left_primary_crossmember() {
        // Test 10146's structure channels, in file order (curves 093 to 100).
        let chans = [
            ev5("FLLR", "LEFT REAR SEAT CROSSMEMBER X", false),
            ev5("FLRR", "RIGHT REAR SEAT CROSSMEMBER X", false),
            ev5("ENGN", "TOP OF ENGINE X", false),
            ev5("FLLR", "LEFT REAR SEAT CROSSMEMBER XR", true),
        ];
        let rev: Vec<_> = chans.iter().rev().cloned().collect();
        assert_eq!(choose(&chans), Some((0, Place::RearSeatCrossmember)));
        // Order in the file does not matter: left primary wins.
        assert_eq!(choose(&rev), Some((3, Place::RearSeatCrossmember)));
        assert_eq!(chans[2].place(), None);
    }

    #[test]
    fn order_of_places() {
        let chans = [
            ev5("SILL", "LEFT SILL X", false),
            ev5("FLRR", "RIGHT REAR SEAT CROSSMEMBER X", true),
            ev5("VECG", "VEHICLE CG X", true),
        ];
        assert_eq!(choose(&chans), Some((2, Place::VehicleCg)));
        assert_eq!(choose(&chans[..2]), Some((1, Place::RearSeatCrossmember)));
        assert_eq!(choose(&chans[..1]), Some((0, Place::OccupantCompartment)));
    }

    #[test]
    fn never_a_dummy_a_load_cell_or_the_crush_zone() {
        let mut dummy = ev5("HDCG", "DRIVER HEAD X", false);
        dummy.occupant = true;
        let mut load = ev5("LC0101", "BARRIER LOAD CELL", false);
        load.acceleration = false;
        let mut z = ev5("VECG", "VEHICLE CG Z", false);
        z.x_axis = false;
        let engine_xm = ev5("ENXM", "ENGINE CROSSMEMBER X", false);
        assert_eq!(choose(&[dummy, load, z, engine_xm]), None);
    }

    #[test]
    fn iso_codes() {
        let iso = |main: &str, fine: &str| ChannelFacts {
            acceleration: true,
            x_axis: true,
            occupant: false,
            redundant: false,
            words: vec![main.into(), fine.into()],
            iso_location: Some((main.into(), fine.into())),
        };
        assert_eq!(iso("VEHC", "CG").place(), Some(Place::VehicleCg));
        assert_eq!(iso("SILL", "LE").place(), Some(Place::OccupantCompartment));
        assert_eq!(iso("SILL", "LE").side(), Side::Left);
        assert_eq!(iso("HEAD", "00").place(), None);
        assert_eq!(iso("ENGN", "00").place(), None);
        let chans = [iso("SILL", "RI"), iso("BPIL", "LE"), iso("VEHC", "CG")];
        assert_eq!(choose(&chans), Some((2, Place::VehicleCg)));
        assert_eq!(choose(&chans[..2]), Some((1, Place::OccupantCompartment)));
    }
}
