//! Time scales: UTC at the boundary, TT inside.
//!
//! Scenario epochs are UTC strings; the dynamics run on elapsed seconds from
//! the scenario epoch, and models that need an absolute time (Earth rotation,
//! ephemerides) take TT (or TDB) seconds past J2000 through [`tt_seconds_past_j2000`].
//! Leap seconds come from hifitime's built-in table.
//!
//! # Leap seconds
//!
//! UTC labels the inserted second `23:59:60` (IERS Bulletin C; ITU-R TF.460-6).
//! hifitime 4 counts UTC without leap seconds: `Epoch::from_gregorian_utc(2016,
//! 12, 31, 23, 59, 60, 0)` (and the string `2016-12-31T23:59:60 UTC`) gives the
//! same epoch as `23:59:59`, one second early, and no UTC-scale `Epoch` can hold
//! an instant inside a leap second. Its UTC → TAI lookup also compares the UTC
//! count in f64 (an ulp of 4.8e-7 s in 2017), so the last ~0.24 µs before each
//! leap second gain a whole second, and its TAI → UTC conversion compares TAI
//! against the table's UTC dates, so during the TAI − UTC seconds (36 s at the
//! end of 2016) before each leap second, and during it, a TAI or TT epoch
//! prints one second early.
//!
//! So this module does the UTC ↔ TAI step itself, in integer nanoseconds,
//! with hifitime's table (its IERS entries, the ones hifitime's UTC uses: TAI −
//! UTC = 10 s from 1972, +1 s at each leap second, and 0 before 1972, which is
//! hifitime's convention, not the historical offset):
//!
//! - [`parse_utc`] returns the instant in hifitime's TAI scale. A seconds field
//!   of 60 is accepted only where the table has a leap second (the end of
//!   2016-12-31, 2015-06-30, …) and is then the distinct instant one second
//!   after `23:59:59`; anywhere else it is a [`TimeError::NotALeapSecond`].
//! - [`format_utc`] prints an instant inside a leap second as `23:59:60.xxx`,
//!   and every other instant with the UTC label that [`parse_utc`] reads back
//!   to the same nanosecond. The one exception is hifitime's own model: its
//!   TAI − UTC jumps from 0 to 10 s at 1972-01-01, so the TAI instants
//!   1972-01-01T00:00:00–00:00:10 TAI have no UTC label; they print as
//!   `1972-01-01T00:00:00–10 UTC` (which reads back 10 s later).

use hifitime::leap_seconds::LatestLeapSeconds;
use hifitime::{Duration, Epoch, TimeScale};
use std::ops::Range;
use std::str::FromStr;
use thiserror::Error;

/// hifitime's epoch; [`parse_utc`] returns it in hifitime's TAI scale.
pub use hifitime::Epoch as UtcEpoch;

const NANOSECONDS_PER_SECOND: i128 = 1_000_000_000;

/// Why a string is not a UTC epoch.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum TimeError {
    /// hifitime could not read the string (or it is not a calendar date).
    #[error("{reason}")]
    Parse {
        /// The string given.
        text: String,
        /// Why (hifitime's message, or ours).
        reason: String,
    },
    /// The string names a time scale other than UTC.
    #[error("expected a UTC epoch, got time scale {scale}")]
    NotUtc {
        /// The time scale named.
        scale: String,
    },
    /// A seconds field of 60 where there is no leap second.
    #[error(
        "a seconds field of 60 names a leap second, but none follows {second_before} \
         (hifitime's leap-second table; the latest is {latest})"
    )]
    NotALeapSecond {
        /// The string given.
        text: String,
        /// The UTC second the `:60` would follow, e.g. `2016-12-30T23:59:59 UTC`.
        second_before: String,
        /// The latest leap second in the table, e.g. `2016-12-31T23:59:60 UTC`.
        latest: String,
    },
}

/// The IERS leap seconds of hifitime's table, oldest first, as (UTC instant at
/// which the new offset starts, in ns past J1900 counted in UTC; the new
/// TAI − UTC, ns). hifitime stores the start as whole seconds and the offsets as
/// whole seconds, so the conversion to integers is exact.
fn iers_offsets() -> impl Iterator<Item = (i128, i128)> {
    LatestLeapSeconds::default().filter(|leap| leap.announced_by_iers).map(|leap| {
        (leap.timestamp_tai_s as i128 * NANOSECONDS_PER_SECOND, leap.delta_at as i128 * NANOSECONDS_PER_SECOND)
    })
}

/// TAI − UTC (ns) in force at the UTC count `utc_ns` (0 before 1972, as in hifitime).
fn tai_minus_utc(utc_ns: i128) -> i128 {
    iers_offsets().take_while(|&(start, _)| utc_ns >= start).last().map_or(0, |(_, offset)| offset)
}

/// Whether a one-second leap second ends at the UTC count `utc_ns` (ns): the
/// offset steps up by exactly 1 s there.
fn is_leap_second_end(utc_ns: i128) -> bool {
    let mut previous = None;
    for (start, offset) in iers_offsets() {
        if start == utc_ns {
            return previous.is_some_and(|before| offset - before == NANOSECONDS_PER_SECOND);
        }
        previous = Some(offset);
    }
    false
}

/// The UTC label of a TAI count (ns): `(utc_ns, leap)`, where `leap` means the
/// instant is inside a leap second and `utc_ns` is then the count of the
/// `23:59:59` before it plus the fraction of the leap second elapsed.
fn utc_from_tai(tai_ns: i128) -> (i128, bool) {
    let mut offset = 0;
    for (start, new_offset) in iers_offsets() {
        if tai_ns >= start + new_offset {
            offset = new_offset;
        } else {
            let utc_ns = tai_ns - offset;
            if utc_ns >= start && new_offset - offset == NANOSECONDS_PER_SECOND {
                // In [start + offset, start + new_offset) TAI: the inserted second.
                return (utc_ns - NANOSECONDS_PER_SECOND, true);
            }
            return (utc_ns, false);
        }
    }
    (tai_ns - offset, false)
}

/// The byte range of the seconds field: the digits after the second `:` (the
/// date has none, a time-zone offset comes after the seconds).
fn seconds_field(text: &str) -> Option<Range<usize>> {
    let first = text.find(':')?;
    let second = first + 1 + text[first + 1..].find(':')?;
    let start = second + 1;
    let digits = text[start..].bytes().take_while(u8::is_ascii_digit).count();
    (digits > 0).then_some(start..start + digits)
}

/// Parse an ISO 8601 / RFC 3339 UTC epoch, e.g. `2026-03-20T12:00:00`,
/// `2026-03-20T12:00:00.5 UTC`, `2026-03-20T12:00:00Z` or
/// `2026-03-20T13:00:00+01:00`. A string without a time-scale suffix is read as
/// UTC.
///
/// The epoch is returned in hifitime's TAI scale (TAI = UTC + TAI − UTC from
/// hifitime's leap-second table, see the [module notes](self)): TT, TDB and
/// [`format_utc`] work as for any epoch. A seconds field of 60 is a leap second
/// if the table has one there, else an error:
///
/// ```
/// use ffsim::astro::time::{format_utc, parse_utc, tt_seconds_past_j2000};
/// let before = parse_utc("2016-12-31T23:59:59").unwrap();
/// let leap = parse_utc("2016-12-31T23:59:60.5").unwrap();
/// let after = parse_utc("2017-01-01T00:00:00").unwrap();
/// assert_eq!(tt_seconds_past_j2000(&leap) - tt_seconds_past_j2000(&before), 1.5);
/// assert_eq!(tt_seconds_past_j2000(&after) - tt_seconds_past_j2000(&before), 2.0);
/// assert_eq!(format_utc(&leap), "2016-12-31T23:59:60.500000000 UTC");
/// assert!(parse_utc("2016-12-30T23:59:60").is_err()); // no leap second that day
/// ```
pub fn parse_utc(text: &str) -> Result<Epoch, TimeError> {
    let trimmed = text.trim();
    // hifitime also reads "JD …", "MJD …" and "SEC …", and panics on a
    // non-finite number there ("JD 1e999 UTC"): only calendar dates here.
    if ["JD", "MJD", "SEC"].iter().any(|prefix| trimmed.starts_with(prefix)) {
        return Err(TimeError::Parse {
            text: trimmed.to_string(),
            reason: "a JD, MJD or SEC count, not a calendar date and time (YYYY-MM-DDThh:mm:ss)".to_string(),
        });
    }
    let has_scale = trimmed.split_whitespace().count() > 1 || trimmed.ends_with('Z');
    let mut candidate = if has_scale { trimmed.to_string() } else { format!("{trimmed} UTC") };
    // hifitime overflows (a panic in debug builds, a wrong value in release)
    // on a year near i32::MAX and on more than 9 fractional digits.
    if trimmed.starts_with('-') || trimmed.bytes().take_while(u8::is_ascii_digit).count() != 4 {
        return Err(TimeError::Parse {
            text: trimmed.to_string(),
            reason: "expected a four-digit year, 0000 to 9999 (YYYY-MM-DDThh:mm:ss)".to_string(),
        });
    }
    let seconds = seconds_field(&candidate);
    if let Some(range) = &seconds {
        if let Some(fraction) = candidate[range.end..].strip_prefix('.') {
            if fraction.bytes().take_while(u8::is_ascii_digit).count() > 9 {
                return Err(TimeError::Parse {
                    text: trimmed.to_string(),
                    reason: "more than 9 fractional digits of a second (the resolution is 1 ns)".to_string(),
                });
            }
        }
    }
    // hifitime reads `:60` as `:59`: read `:59` and add the second back below.
    let leap = match seconds {
        Some(range) if candidate[range.clone()].parse::<u32>() == Ok(60) => {
            candidate.replace_range(range, "59");
            true
        }
        _ => false,
    };
    let epoch = Epoch::from_str(&candidate)
        .map_err(|e| TimeError::Parse { text: trimmed.to_string(), reason: e.to_string() })?;
    if epoch.time_scale != TimeScale::UTC {
        return Err(TimeError::NotUtc { scale: format!("{:?}", epoch.time_scale) });
    }
    // A UTC-scale epoch holds the UTC count itself (time-zone offset applied).
    let utc_ns = epoch.to_utc_duration().total_nanoseconds();
    let tai_ns = if leap {
        let second_start = utc_ns.div_euclid(NANOSECONDS_PER_SECOND) * NANOSECONDS_PER_SECOND;
        if !is_leap_second_end(second_start + NANOSECONDS_PER_SECOND) {
            let latest = iers_offsets().last().map_or(0, |(start, _)| start);
            return Err(TimeError::NotALeapSecond {
                text: trimmed.to_string(),
                second_before: format!("{}", utc_epoch(second_start)),
                latest: format_leap_second(latest - NANOSECONDS_PER_SECOND, 0),
            });
        }
        utc_ns + tai_minus_utc(utc_ns) + NANOSECONDS_PER_SECOND
    } else {
        utc_ns + tai_minus_utc(utc_ns)
    };
    Ok(Epoch::from_tai_duration(Duration::from_total_nanoseconds(tai_ns)))
}

/// TT seconds past J2000 (2000-01-01T12:00:00 TT).
pub fn tt_seconds_past_j2000(epoch: &Epoch) -> f64 {
    epoch.to_tt_since_j2k().to_seconds()
}

/// TAI − UTC in effect at `epoch`, s (hifitime's IERS table; during an
/// inserted second, the new offset).
pub fn tai_minus_utc_s(epoch: &Epoch) -> f64 {
    let tai_ns = epoch.to_tai_duration().total_nanoseconds();
    let (utc_ns, _) = utc_from_tai(tai_ns);
    (tai_ns - utc_ns) as f64 / NANOSECONDS_PER_SECOND as f64
}

/// The instant `tt_s` TT seconds past J2000 (the inverse of [`tt_seconds_past_j2000`]).
pub fn epoch_from_tt_seconds_past_j2000(tt_s: f64) -> Epoch {
    Epoch::from_tt_duration(Duration::from_seconds(tt_s)) + (j2000_tt() - Epoch::from_tt_duration(Duration::ZERO))
}

/// 2000-01-01T12:00:00 TT.
fn j2000_tt() -> Epoch {
    Epoch::from_gregorian(2000, 1, 1, 12, 0, 0, 0, TimeScale::TT)
}

/// TT − TAI, s (IAU 1991 definition of TT).
pub const TT_MINUS_TAI_S: f64 = 32.184;

/// TDB seconds past J2000.
pub fn tdb_seconds_past_j2000(epoch: &Epoch) -> f64 {
    epoch.to_tdb_seconds()
}

fn utc_epoch(utc_ns: i128) -> Epoch {
    Epoch::from_utc_duration(Duration::from_total_nanoseconds(utc_ns))
}

/// `YYYY-MM-DDThh:mm:60[.nnnnnnnnn] UTC` for the leap second after the UTC
/// second starting at `second_before_ns`, `nanos` into it.
fn format_leap_second(second_before_ns: i128, nanos: u32) -> String {
    let (y, mo, d, h, mi, _, _) = utc_epoch(second_before_ns).to_gregorian(TimeScale::UTC);
    let fraction = if nanos == 0 { String::new() } else { format!(".{nanos:09}") };
    format!("{y:04}-{mo:02}-{d:02}T{h:02}:{mi:02}:60{fraction} UTC")
}

/// The epoch as an ISO 8601 UTC string, `YYYY-MM-DDThh:mm:ss[.nnnnnnnnn] UTC`.
///
/// An instant inside a leap second prints as `23:59:60.nnnnnnnnn`, which
/// [`parse_utc`] reads back to the same instant (see the [module notes](self)
/// for why this does not go through hifitime's UTC conversion).
pub fn format_utc(epoch: &Epoch) -> String {
    let tai_ns = epoch.to_tai_duration().total_nanoseconds();
    match utc_from_tai(tai_ns) {
        (utc_ns, true) => {
            let second_start = utc_ns.div_euclid(NANOSECONDS_PER_SECOND) * NANOSECONDS_PER_SECOND;
            // The fraction is in [0, 1 s), so it fits a u32.
            let nanos = u32::try_from(utc_ns - second_start).unwrap_or(0);
            format_leap_second(second_start, nanos)
        }
        (utc_ns, false) => format!("{}", utc_epoch(utc_ns)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn j2000_is_noon_tt() {
        // 2000-01-01T11:58:55.816 UTC = 12:00:00 TT (TT − UTC = 32.184 + 32 s).
        let e = parse_utc("2000-01-01T11:58:55.816").unwrap();
        assert!(tt_seconds_past_j2000(&e).abs() < 1e-6);
    }

    #[test]
    fn leap_seconds_enter_tt() {
        // 2020-06-01T00:00:00 UTC is 7456.5 calendar days after J2000 and
        // TT − UTC = 37 s + 32.184 s there (IERS Bulletin C).
        let e = parse_utc("2020-06-01T00:00:00").unwrap();
        assert!((tt_seconds_past_j2000(&e) - (7456.5 * 86400.0 + 69.184)).abs() < 1e-6);
    }

    #[test]
    fn rejects_garbage() {
        assert!(parse_utc("not a date").is_err());
        assert!(matches!(parse_utc("2026-03-20T12:00:00 TAI"), Err(TimeError::NotUtc { .. })));
        // hifitime panics on these; they are calendar-only errors here.
        for text in [
            "JD 5E1544 UTC",
            "MJD 51E544 UTC",
            "SEC 1e999 UTC",
            "JD 2451545.0 UTC",
            "2016-12-31T23:59:59.1234567899",
            "2147483647-12-31T23:59:59",
        ] {
            assert!(matches!(parse_utc(text), Err(TimeError::Parse { .. })), "{text}");
        }
    }

    /// Same TT as hifitime's own UTC → TT away from the leap-second windows,
    /// so scenarios run exactly as before.
    #[test]
    fn agrees_with_hifitime_away_from_leap_seconds() {
        for text in ["1969-07-20T20:17:40", "1999-12-31T23:59:59.5", "2000-01-01T11:58:55.816", "2026-03-20T12:00:00"] {
            let hifitime = Epoch::from_str(&format!("{text} UTC")).unwrap();
            let ours = parse_utc(text).unwrap();
            assert_eq!(tt_seconds_past_j2000(&ours), tt_seconds_past_j2000(&hifitime), "{text}");
            assert_eq!(format_utc(&ours), format!("{hifitime}"), "{text}");
        }
    }

    /// Regression: `2016-12-31T23:59:60` was read as 23:59:59 (hifitime's UTC
    /// has no leap second). It is now the second between 23:59:59 and
    /// 00:00:00, whose TAI − UTC are 36 s and 37 s (IERS Bulletin C 52).
    #[test]
    fn leap_second_is_its_own_instant() {
        let tt = |text: &str| tt_seconds_past_j2000(&parse_utc(text).unwrap());
        let midnight = tt("2017-01-01T00:00:00");
        for (text, before_midnight) in [
            ("2016-12-31T23:59:58", 3.0),
            ("2016-12-31T23:59:59", 2.0),
            ("2016-12-31T23:59:59.9999999", 1.0000001),
            ("2016-12-31T23:59:60", 1.0),
            ("2016-12-31T23:59:60.25", 0.75),
            ("2016-12-31T23:59:60.999999999 UTC", 0.000000001),
            ("2016-12-31T23:59:60Z", 1.0),
            ("2017-01-01T00:59:60+01:00", 1.0),
            // 550 days to go, the leap second of 2016 and the rest of this one.
            ("2015-06-30T23:59:60", 86400.0 * 550.0 + 2.0),
        ] {
            let error = (midnight - tt(text) - before_midnight).abs();
            assert!(error < 1e-6, "{text}: {} s before midnight", midnight - tt(text));
        }
        // TAI − UTC = 37 s after it (Bulletin C): 00:00:00 UTC = 00:00:37 TAI.
        let tai = parse_utc("2017-01-01T00:00:00").unwrap().to_tai_duration();
        assert_eq!(tai, Epoch::from_gregorian_tai(2017, 1, 1, 0, 0, 37, 0).to_tai_duration());
        let leap = parse_utc("2016-12-31T23:59:60").unwrap().to_tai_duration();
        assert_eq!(leap, Epoch::from_gregorian_tai(2017, 1, 1, 0, 0, 36, 0).to_tai_duration());
    }

    #[test]
    fn sixty_seconds_without_a_leap_second_is_an_error() {
        for text in [
            "2016-12-30T23:59:60",       // the day before
            "2017-12-31T23:59:60",       // no leap second at the end of 2017
            "2016-12-31T23:58:60",       // the right day, the wrong minute
            "2016-12-31T22:59:60",       // ... hour
            "1971-12-31T23:59:60",       // the 1972 step is not a one-second leap
            "2016-12-31T23:59:60+01:00", // 22:59:60 UTC
        ] {
            match parse_utc(text) {
                Err(TimeError::NotALeapSecond { second_before, latest, .. }) => {
                    assert_eq!(latest, "2016-12-31T23:59:60 UTC", "{text}");
                    assert!(second_before.ends_with(":59 UTC"), "{text}: {second_before}");
                }
                other => panic!("{text}: {other:?}"),
            }
        }
        let message = parse_utc("2016-12-30T23:59:60").unwrap_err().to_string();
        assert!(message.contains("leap second") && message.contains("2016-12-30T23:59:59 UTC"), "{message}");
        assert!(parse_utc("2016-12-31T23:59:61").is_err());
    }

    /// Four-digit years only (hifitime misreads a signed or five-digit
    /// year); an offset from UTC is converted.
    #[test]
    fn years_and_offsets() {
        for text in ["-0500-03-20T12:00:00", "20260-03-20T12:00:00", "26-03-20T12:00:00", "99999999999-01-01T00:00:00"]
        {
            let e = parse_utc(text).unwrap_err().to_string();
            assert!(e.contains("four-digit year"), "{text}: {e}");
        }
        assert_eq!(parse_utc("2026-03-20T12:00:00+02:00").unwrap(), parse_utc("2026-03-20T10:00:00").unwrap());
        assert_eq!(parse_utc("0500-03-20T12:00:00Z").unwrap(), parse_utc("0500-03-20T12:00:00").unwrap());
    }

    /// `format_utc` prints the leap second as 23:59:60 and reads back exactly,
    /// also for TAI and TT epochs (hifitime's TAI → UTC prints 00:00:34 TAI,
    /// which is 23:59:58 UTC, as 23:59:57).
    #[test]
    fn format_utc_prints_the_leap_second_and_round_trips() {
        for text in [
            "2016-12-31T23:59:23",
            "2016-12-31T23:59:58",
            "2016-12-31T23:59:59",
            "2016-12-31T23:59:59.999999999",
            "2016-12-31T23:59:60",
            "2016-12-31T23:59:60.250000000",
            "2016-12-31T23:59:60.999999999",
            "2017-01-01T00:00:00",
            "2017-01-01T00:00:00.000000001",
            "2015-06-30T23:59:60.5",
            "1972-06-30T23:59:60",
            "1960-01-01T00:00:00",
        ] {
            let epoch = parse_utc(text).unwrap();
            let printed = format_utc(&epoch);
            let expected = if text.contains('.') && text.ends_with(".5") {
                text.replace(".5", ".500000000")
            } else {
                text.to_string()
            };
            assert_eq!(printed, format!("{expected} UTC"), "{text}");
            assert_eq!(parse_utc(&printed).unwrap(), epoch, "{text} round trip");
        }
        let tai = |s: u8, nanos: u32| Epoch::from_gregorian_tai(2017, 1, 1, 0, 0, s, nanos);
        assert_eq!(format_utc(&tai(34, 0)), "2016-12-31T23:59:58 UTC");
        assert_eq!(format_utc(&tai(36, 500_000_000)), "2016-12-31T23:59:60.500000000 UTC");
        assert_eq!(format_utc(&tai(37, 0)), "2017-01-01T00:00:00 UTC");
        let tt = tai(36, 0).to_time_scale(TimeScale::TT);
        assert_eq!(format_utc(&tt), "2016-12-31T23:59:60 UTC");
    }
}
