//! The cost unit. The domains' action costs (walking times included) are whole tenths of a second, because PDDL planners
//! (Fast Downward among them) take only integer costs and optimal costs must compare exactly;
//! people, records and the learned models speak in seconds. A cost crosses between the two
//! only through [`seconds`] and [`tenths`].

use courtesy_planner::Cost;

/// Plan-cost units per second.
pub const TENTHS_PER_SECOND: f64 = 10.0;

/// A cost (or a sum or expectation of costs) in tenths of a second, in seconds.
pub fn seconds(tenths: f64) -> f64 {
    tenths / TENTHS_PER_SECOND
}

/// A plan's cost in seconds.
pub fn plan_seconds(cost: Cost) -> f64 {
    seconds(cost as f64)
}

/// A cost in seconds, in tenths of a second.
pub fn tenths(seconds: f64) -> f64 {
    seconds * TENTHS_PER_SECOND
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seconds_and_tenths_convert_both_ways() {
        assert_eq!(plan_seconds(4000), 400.0);
        assert_eq!(seconds(25.0), 2.5);
        assert_eq!(tenths(2.5), 25.0);
        assert_eq!(tenths(seconds(1234.0)), 1234.0);
    }
}
