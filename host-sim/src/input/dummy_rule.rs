//! Which channel of a crash test is a dummy's x acceleration: one rule for
//! the formats that carry dummies (NHTSA EV5, ISO-MME), as
//! [`super::channel_rule`] is for the vehicle pulse.
//!
//! A seat ([`Seat`]) and a body segment ([`Segment`]) are asked for; the
//! channel must be an accelerometer along the dummy's local x axis (forward
//! in the dummy, SAE J211: it rotates with the segment) on vehicle 1 (or
//! the vehicle asked for).
//!
//! * **EV5** (`INSTRUMENTATION` records): `SENLOC` is the seat, NHTSA's
//!   occupant location (`01` the driver, `02` the front passenger, as the
//!   `OCCUPANT` section numbers them); `SENATT` the segment (`CHST` chest,
//!   `PVCN` pelvis, `HDCG` head CG); `SENTYP` `AC`; `AXIS` `XL` (local x).
//!   Primary sensors (`CHSTAT` `P`) come before redundant ones (`R`), then
//!   file order. NHTSA's Camry NCAP test 10146 gives curve 013, `DRIVER
//!   CHEST X` (its redundant partner is 016).
//! * **ISO-MME** (ISO/TS 13499 channel code `TPLLLLF1F2F3DDAF`): the
//!   position `P` is the seat (`1` the driver, `3` the front passenger: the
//!   left and right front seats of a left-hand-drive vehicle), the main
//!   location `LLLL` the segment (`CHST`, `PELV`, `HEAD`), the dimension
//!   `DD` `AC` and the direction `A` `X`; the test object `T` is the
//!   vehicle. ISO-MME has no primary/redundant flag: file order decides.
//!
//! A channel whose file is absent (NHTSA lets a user download some curves
//! of a test) is passed over for the next one that qualifies, with a
//! warning; when none is there, reading the first fails and names its file.
//! When nothing qualifies the error lists the test's dummy x acceleration
//! channels (all its dummy channels when it has none of those), one a line
//! with their descriptions. A CSV or per-curve file holds one channel and
//! no dummy.

use std::fmt;
use std::path::Path;
use std::str::FromStr;

use super::ev5::ChannelRecord;
use super::isomme::ListedChannel;
use super::{Format, InputError, InputErrorKind};

/// The rule in one line, for messages.
pub const RULE: &str = "EV5: SENLOC 01 driver or 02 passenger, SENATT CHST, PVCN or HDCG, SENTYP AC, \
                        AXIS XL, primary before redundant; ISO-MME: position 1 driver or 3 passenger, \
                        location CHST, PELV or HEAD, AC, X";

/// A front seat.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Seat {
    /// The driver (EV5 `01`, ISO-MME position `1`).
    Driver,
    /// The front passenger (EV5 `02`, ISO-MME position `3`).
    Passenger,
}

impl Seat {
    /// `driver`, `passenger`.
    pub fn name(self) -> &'static str {
        match self {
            Seat::Driver => "driver",
            Seat::Passenger => "passenger",
        }
    }

    fn ev5_location(self) -> &'static str {
        match self {
            Seat::Driver => "01",
            Seat::Passenger => "02",
        }
    }

    fn iso_position(self) -> char {
        match self {
            Seat::Driver => '1',
            Seat::Passenger => '3',
        }
    }
}

/// A body segment with an x accelerometer.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Segment {
    /// The chest (thoracic spine; EV5 `CHST`, ISO `CHST`).
    Chest,
    /// The pelvis (EV5 `PVCN`, ISO `PELV`).
    Pelvis,
    /// The head CG (EV5 `HDCG`, ISO `HEAD`).
    Head,
}

impl Segment {
    /// `chest`, `pelvis`, `head`.
    pub fn name(self) -> &'static str {
        match self {
            Segment::Chest => "chest",
            Segment::Pelvis => "pelvis",
            Segment::Head => "head",
        }
    }

    fn ev5_attachment(self) -> &'static str {
        match self {
            Segment::Chest => "CHST",
            Segment::Pelvis => "PVCN",
            Segment::Head => "HDCG",
        }
    }

    fn iso_location(self) -> &'static str {
        match self {
            Segment::Chest => "CHST",
            Segment::Pelvis => "PELV",
            Segment::Head => "HEAD",
        }
    }
}

macro_rules! named_choice {
    ($t:ty, $what:literal, [$($v:expr),+]) => {
        impl FromStr for $t {
            type Err = String;
            fn from_str(s: &str) -> Result<Self, String> {
                let all = [$($v),+];
                all.iter()
                    .copied()
                    .find(|v| v.name().eq_ignore_ascii_case(s.trim()))
                    .ok_or_else(|| {
                        let names: Vec<&str> = all.iter().map(|v| v.name()).collect();
                        format!("unknown {} {s:?}: expected {}", $what, names.join(", "))
                    })
            }
        }
        impl fmt::Display for $t {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str(self.name())
            }
        }
    };
}
named_choice!(Seat, "seat", [Seat::Driver, Seat::Passenger]);
named_choice!(
    Segment,
    "segment",
    [Segment::Chest, Segment::Pelvis, Segment::Head]
);

/// What a reader knows of one channel, in the dummy rule's terms.
#[derive(Clone, Debug, PartialEq, Eq)]
#[allow(clippy::struct_excessive_bools)] // independent facts, not a state machine
pub struct DummyFacts {
    /// The reader's `--channel` selector (EV5 curve, ISO-MME number).
    pub selector: String,
    /// The vehicle (EV5 `VEHNO`, ISO test object), where stated.
    pub vehicle: Option<u32>,
    /// The seat, when it is one of the two front seats.
    pub seat: Option<Seat>,
    /// The segment, when it is one of the three.
    pub segment: Option<Segment>,
    /// On a dummy (EV5 seat location, ISO position or body region).
    pub on_dummy: bool,
    /// An accelerometer along the dummy's local x.
    pub x_acceleration: bool,
    /// A redundant sensor (EV5 `CHSTAT` `R`).
    pub redundant: bool,
    /// Whether its file is there.
    pub present: bool,
    /// The channel with its description, for lists.
    pub listed: String,
}

impl DummyFacts {
    /// An EV5 channel.
    pub fn from_ev5(c: &ChannelRecord) -> Self {
        let on_dummy = !c.location.is_empty() && c.location.bytes().all(|b| b.is_ascii_digit());
        Self {
            selector: format!("{:03}", c.curve),
            vehicle: c.vehicle,
            seat: [Seat::Driver, Seat::Passenger]
                .into_iter()
                .find(|s| on_dummy && c.location == s.ev5_location()),
            segment: [Segment::Chest, Segment::Pelvis, Segment::Head]
                .into_iter()
                .find(|s| c.attachment == s.ev5_attachment()),
            on_dummy,
            x_acceleration: c.sensor_type == "AC" && c.axis == "XL",
            redundant: c.redundant,
            present: c.present,
            listed: c.listed.clone(),
        }
    }

    /// An ISO-MME channel, by its code `TPLLLLF1F2F3DDAF`.
    pub fn from_iso(c: &ListedChannel) -> Self {
        let code = c.code.as_str();
        let part = |a: usize, b: usize| code.get(a..b).unwrap_or("");
        let position = part(1, 2).chars().next().unwrap_or('0');
        let main = part(2, 6);
        let on_dummy =
            position.is_ascii_digit() && position != '0' || super::channel_rule::iso_on_dummy(main);
        Self {
            selector: c.number.clone(),
            vehicle: part(0, 1).chars().next().and_then(|t| t.to_digit(10)),
            seat: [Seat::Driver, Seat::Passenger]
                .into_iter()
                .find(|s| position == s.iso_position()),
            segment: [Segment::Chest, Segment::Pelvis, Segment::Head]
                .into_iter()
                .find(|s| main == s.iso_location()),
            on_dummy,
            x_acceleration: part(12, 14) == "AC" && part(14, 15) == "X",
            redundant: false,
            present: c.present,
            listed: c.listed.clone(),
        }
    }

    fn qualifies(&self, seat: Seat, segment: Segment, vehicle: u32) -> bool {
        self.on_dummy
            && self.x_acceleration
            && self.seat == Some(seat)
            && self.segment == Some(segment)
            && self.vehicle.is_none_or(|v| v == vehicle)
    }
}

/// The channels that qualify for `seat`'s `segment` on `vehicle`, best
/// first: primary before redundant, then file order (indices into
/// `channels`).
pub fn ranked(channels: &[DummyFacts], seat: Seat, segment: Segment, vehicle: u32) -> Vec<usize> {
    let mut found: Vec<usize> = (0..channels.len())
        .filter(|&i| channels[i].qualifies(seat, segment, vehicle))
        .collect();
    found.sort_by_key(|&i| (channels[i].redundant, i));
    found
}

/// The dummy channel the rule chose.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DummyChannel {
    /// Its `--channel` selector for [`super::read_pulse`].
    pub selector: String,
    /// Its vehicle, where stated.
    pub vehicle: Option<u32>,
    /// The channel with its description.
    pub listed: String,
    /// What a user should know (a preferred channel whose file is absent).
    pub warnings: Vec<String>,
}

/// Chooses `seat`'s `segment` x acceleration among `channels` (see the
/// module docs); `shown` names the file in the error.
pub fn choose(
    shown: &Path,
    channels: &[DummyFacts],
    seat: Seat,
    segment: Segment,
    vehicle: u32,
) -> Result<DummyChannel, InputError> {
    let ranked = ranked(channels, seat, segment, vehicle);
    let Some(&best) = ranked.first() else {
        let listed = |keep: &dyn Fn(&DummyFacts) -> bool| -> Vec<String> {
            channels
                .iter()
                .filter(|c| c.on_dummy && keep(c))
                .map(|c| {
                    if c.present {
                        c.listed.clone()
                    } else {
                        format!("{}  (file absent)", c.listed)
                    }
                })
                .collect()
        };
        let mut candidates = listed(&|c| c.x_acceleration);
        if candidates.is_empty() {
            candidates = listed(&|_| true);
        }
        return Err(InputError::file(
            shown,
            InputErrorKind::NoDummyChannel {
                seat: seat.name(),
                segment: segment.name(),
                rule: RULE,
                candidates,
            },
        ));
    };
    let chosen = ranked
        .iter()
        .copied()
        .find(|&i| channels[i].present)
        .unwrap_or(best);
    let mut warnings = Vec::new();
    if chosen != best {
        warnings.push(format!(
            "{}: its file is absent; reading {} instead",
            channels[best].listed, channels[chosen].listed
        ));
    }
    let c = &channels[chosen];
    Ok(DummyChannel {
        selector: c.selector.clone(),
        vehicle: c.vehicle,
        listed: c.listed.clone(),
        warnings,
    })
}

/// The dummy channel of the test at `path` for `seat`'s `segment` on
/// `vehicle` (1 when `None`).
pub fn find(
    path: &Path,
    seat: Seat,
    segment: Segment,
    vehicle: Option<u32>,
) -> Result<DummyChannel, InputError> {
    let vehicle = vehicle.unwrap_or(1);
    let (shown, facts): (std::path::PathBuf, Vec<DummyFacts>) = match super::detect_format(path)? {
        Format::Ev5 => {
            let (shown, records) = super::ev5::channel_records(path)?;
            (shown, records.iter().map(DummyFacts::from_ev5).collect())
        }
        Format::IsoMme => {
            let (shown, listed) = super::isomme::channel_list(path)?;
            (shown, listed.iter().map(DummyFacts::from_iso).collect())
        }
        Format::Csv | Format::NhtsaTsv => (path.to_path_buf(), Vec::new()),
    };
    choose(&shown, &facts, seat, segment, vehicle)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ev5(curve: u32, loc: &str, att: &str, axis: &str, redundant: bool) -> DummyFacts {
        DummyFacts::from_ev5(&ChannelRecord {
            vehicle: Some(1),
            curve,
            sensor_type: "AC".into(),
            location: loc.into(),
            attachment: att.into(),
            axis: axis.into(),
            redundant,
            present: true,
            listed: format!("{curve:03} AC {loc} {att} {axis}"),
        })
    }

    #[test]
    fn camry_driver_chest_is_curve_13_primary_before_redundant() {
        // Test 10146's order: head X, chest X, chest X redundant, pelvis X,
        // the passenger's chest, the crossmember.
        let chans = [
            ev5(1, "01", "HDCG", "XL", false),
            ev5(14, "01", "CHST", "YL", false),
            ev5(16, "01", "CHST", "XL", true),
            ev5(13, "01", "CHST", "XL", false),
            ev5(20, "01", "PVCN", "XL", false),
            ev5(59, "02", "CHST", "XL", false),
            ev5(93, "NA", "FLLR", "XG", false),
        ];
        let p = Path::new("v10146.EV5");
        let pick = |seat, seg| choose(p, &chans, seat, seg, 1).map(|c| c.selector);
        assert_eq!(pick(Seat::Driver, Segment::Chest).unwrap(), "013");
        assert_eq!(pick(Seat::Driver, Segment::Pelvis).unwrap(), "020");
        assert_eq!(pick(Seat::Driver, Segment::Head).unwrap(), "001");
        assert_eq!(pick(Seat::Passenger, Segment::Chest).unwrap(), "059");
        let e = pick(Seat::Passenger, Segment::Head)
            .unwrap_err()
            .to_string();
        assert!(e.contains("no passenger head x acceleration"), "{e}");
        assert!(e.contains("\n  013 AC 01 CHST XL"), "{e}");
        assert!(!e.contains("FLLR"), "{e}");
        // Vehicle 2 has none of them.
        assert!(choose(p, &chans, Seat::Driver, Segment::Chest, 2).is_err());
    }

    #[test]
    fn an_absent_primary_gives_way_to_a_present_redundant_with_a_warning() {
        let mut primary = ev5(13, "01", "CHST", "XL", false);
        primary.present = false;
        let chans = [primary, ev5(16, "01", "CHST", "XL", true)];
        let c = choose(Path::new("t"), &chans, Seat::Driver, Segment::Chest, 1).unwrap();
        assert_eq!(c.selector, "016");
        assert!(c.warnings[0].contains("013") && c.warnings[0].contains("absent"));
    }

    #[test]
    fn iso_codes() {
        let iso = |n: &str, code: &str| {
            DummyFacts::from_iso(&ListedChannel {
                number: n.into(),
                code: code.into(),
                present: true,
                listed: format!("{n} {code}"),
            })
        };
        let chans = [
            iso("001", "10VEHCCG0000ACXD"),
            iso("002", "11HEAD0000H3ACXA"),
            iso("003", "11CHST0000H3ACYC"),
            iso("004", "11CHST0000H3ACXC"),
            iso("005", "13CHST0000H3ACXC"),
            iso("006", "11PELV0000H3ACXA"),
            iso("007", "11CHST0000H3DSXC"),
        ];
        let p = Path::new("T01.chn");
        let pick = |seat, seg| choose(p, &chans, seat, seg, 1).unwrap().selector;
        assert_eq!(pick(Seat::Driver, Segment::Chest), "004");
        assert_eq!(pick(Seat::Passenger, Segment::Chest), "005");
        assert_eq!(pick(Seat::Driver, Segment::Pelvis), "006");
        assert_eq!(pick(Seat::Driver, Segment::Head), "002");
        assert!(!chans[0].on_dummy);
        let e = choose(p, &chans[..1], Seat::Driver, Segment::Chest, 1)
            .unwrap_err()
            .to_string();
        assert!(e.contains("The test has no dummy channel."), "{e}");
    }

    #[test]
    fn names_parse() {
        assert_eq!("Driver".parse::<Seat>(), Ok(Seat::Driver));
        assert_eq!("pelvis".parse::<Segment>(), Ok(Segment::Pelvis));
        let e = "rear".parse::<Seat>().unwrap_err();
        assert!(e.contains("driver, passenger"), "{e}");
        assert_eq!(Segment::Head.to_string(), "head");
    }
}
