//! Why a flight stops stepping, as the engine carries it.

use crate::error::Error;

/// Why a flight cannot step on, inside the engine: the flight's own failures (its trajectory
/// went non-finite, it reached the time limit) and a step asked after the end. Small and
/// `Copy` (16 bytes, where an [`Error`] is several times that), so that the Monte Carlo lanes
/// carry their step results in registers instead of copying errors around. The public API
/// returns the [`Error`] variant of the same name (`From`); the Monte Carlo engine turns a
/// flight's `Halt` into that error only when the flight ends on it, and sorts it with
/// [`FailureKind::of`](crate::montecarlo::FailureKind::of).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Halt {
    /// [`Error::NonFinite`]: the step starting at `time` (s) produced a non-finite state.
    NonFinite { time: f64 },
    /// [`Error::TimeLimit`]: no impact before `t_max` (s).
    TimeLimit { t_max: f64 },
    /// [`Error::FlightOver`]: a step asked after the contact at `time` (s).
    FlightOver { time: f64 },
}

impl From<Halt> for Error {
    #[cold]
    fn from(h: Halt) -> Error {
        match h {
            Halt::NonFinite { time } => Error::NonFinite { time },
            Halt::TimeLimit { t_max } => Error::TimeLimit { t_max },
            Halt::FlightOver { time } => Error::FlightOver { time },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_halt_is_the_error_of_its_name_with_its_value() {
        assert_eq!(
            Error::from(Halt::NonFinite { time: 1.5 }),
            Error::NonFinite { time: 1.5 }
        );
        assert_eq!(
            Error::from(Halt::TimeLimit { t_max: 60.0 }),
            Error::TimeLimit { t_max: 60.0 }
        );
        assert_eq!(
            Error::from(Halt::FlightOver { time: 2.25 }),
            Error::FlightOver { time: 2.25 }
        );
        assert_eq!(std::mem::size_of::<Halt>(), 16);
    }
}
