//! The paper's reported figures (`../shared/paper/results.csv`, copied into `data/`), found by
//! world and robots, to print beside ours.

use std::collections::BTreeMap;

/// The paper's Table II, the home and the proactive run, as `results.csv` reports them.
const PAPER_RESULTS: &str = include_str!("../data/paper-results.csv");

/// The paper's row for these robots in this world, as column -> value.
pub fn paper_row(world: &str, robots: &[String], proactive: bool) -> Option<BTreeMap<String, String>> {
    let mut lines = PAPER_RESULTS.lines();
    let head: Vec<&str> = lines.next()?.split(',').collect();
    let mut want: Vec<&str> = robots.iter().map(String::as_str).collect();
    want.sort_unstable();
    let world_key = if proactive { "restaurant-proactive".to_string() } else { world.to_string() };
    for line in lines {
        let cells: Vec<&str> = line.split(',').collect();
        let Some(robots) = cells.get(1) else { continue };
        let mut have: Vec<&str> = robots.split('+').map(|r| r.split(' ').next().unwrap_or(r)).collect();
        have.sort_unstable();
        let same = if proactive { cells[0] == world_key } else { cells[0] == world_key && have == want };
        if same {
            return Some(head.iter().zip(&cells).map(|(h, c)| (h.to_string(), c.to_string())).collect());
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_rows_are_found_by_robot_set() {
        let row =
            paper_row("restaurant", &["server".into(), "cook".into(), "cleaner".into()], false).unwrap();
        assert_eq!(row["myopic"], "873");
        assert_eq!(row["courteous"], "721");
        let row = paper_row("restaurant", &["cleaner".into(), "cook".into()], false).unwrap();
        assert_eq!(row["selfish"], "901");
        assert!(paper_row("restaurant", &["nobody".into()], false).is_none());
        assert_eq!(paper_row("restaurant", &[], true).unwrap()["improvement_vs_myopic_pct"], "31.4");
        assert_eq!(
            paper_row("home", &["kitchen".into(), "living".into()], false).unwrap()
                ["improvement_vs_selfish_pct"],
            "4.03"
        );
    }
}
