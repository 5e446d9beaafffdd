//! What a set of true facts says is where: objects on fixtures with their states, robots at
//! fixtures with what they hold. The map draws a [`Scene`]; it is plain data, tested natively.

use std::collections::BTreeMap;

/// An object as the map shows it.
#[derive(Debug, Clone, PartialEq)]
pub struct ShownObject {
    /// Its name.
    pub name: String,
    /// Its true states: `dirty`, `empty`, `cooked`, and the food it contains.
    pub flags: Vec<String>,
}

/// A robot as the map shows it.
#[derive(Debug, Clone, PartialEq)]
pub struct ShownRobot {
    /// Its id.
    pub id: String,
    /// What it holds.
    pub holding: Vec<String>,
}

/// Where everything is.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Scene {
    /// Objects on each fixture, in fact order.
    pub objects_at: BTreeMap<String, Vec<ShownObject>>,
    /// Robots at each fixture.
    pub robots_at: BTreeMap<String, Vec<ShownRobot>>,
    /// Open fixtures (the home's cabinets and fridge).
    pub open: Vec<String>,
}

fn words(fact: &str) -> Vec<&str> {
    fact.trim_matches(|c| c == '(' || c == ')').split_whitespace().collect()
}

impl Scene {
    /// The scene of `facts`, each like `(at bowl1 counter)`.
    pub fn of(facts: &[String]) -> Scene {
        let parsed: Vec<Vec<&str>> = facts.iter().map(|f| words(f)).collect();
        let flags_of = |item: &str| -> Vec<String> {
            parsed
                .iter()
                .filter(|q| {
                    q.len() >= 2 && q[1] == item && ["dirty", "empty", "cooked", "contains"].contains(&q[0])
                })
                .map(|q| if q[0] == "contains" { q[2].to_string() } else { q[0].to_string() })
                .collect()
        };
        let mut scene = Scene::default();
        for p in &parsed {
            match p.as_slice() {
                ["at", item, at] => scene
                    .objects_at
                    .entry(at.to_string())
                    .or_default()
                    .push(ShownObject { name: item.to_string(), flags: flags_of(item) }),
                ["robot-at", robot, at] => {
                    let holding = parsed
                        .iter()
                        .filter(|q| q.len() == 3 && q[0] == "holding" && q[1] == *robot)
                        .map(|q| q[2].to_string())
                        .collect();
                    scene
                        .robots_at
                        .entry(at.to_string())
                        .or_default()
                        .push(ShownRobot { id: robot.to_string(), holding })
                }
                ["open", at] => scene.open.push(at.to_string()),
                _ => {}
            }
        }
        scene
    }

    /// The flags of `object` in this scene, wherever it is (held objects included).
    pub fn flags(facts: &[String], object: &str) -> Vec<String> {
        facts
            .iter()
            .map(|f| words(f))
            .filter(|q| {
                q.len() >= 2 && q[1] == object && ["dirty", "empty", "cooked", "contains"].contains(&q[0])
            })
            .map(|q| if q[0] == "contains" { format!("contains-{}", q[2]) } else { q[0].to_string() })
            .collect()
    }
}

/// Whether a plan step is a call for help (the restaurant's costly `help-*` actions).
pub fn is_help(action: &str) -> bool {
    action.trim_start_matches('(').starts_with("help-")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn objects_robots_and_states_are_placed() {
        let facts: Vec<String> = [
            "(at bowl1 counter)",
            "(dirty bowl1)",
            "(contains bowl1 oats)",
            "(at mug1 counter)",
            "(robot-at cook stove)",
            "(holding cook pan1)",
            "(cooked pan1)",
            "(open fridge)",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        let s = Scene::of(&facts);
        let on = &s.objects_at["counter"];
        assert_eq!(on[0], ShownObject { name: "bowl1".into(), flags: vec!["dirty".into(), "oats".into()] });
        assert_eq!(on[1].flags, Vec::<String>::new());
        assert_eq!(
            s.robots_at["stove"],
            vec![ShownRobot { id: "cook".into(), holding: vec!["pan1".into()] }]
        );
        assert_eq!(s.open, vec!["fridge".to_string()]);
        assert_eq!(Scene::flags(&facts, "pan1"), vec!["cooked".to_string()]);
        assert_eq!(Scene::flags(&facts, "bowl1"), vec!["dirty".to_string(), "contains-oats".to_string()]);
    }

    #[test]
    fn help_actions_are_recognised() {
        assert!(is_help("(help-pick cleaner server pan1 rack)"));
        assert!(!is_help("(pick cook pan1 rack)"));
    }
}
