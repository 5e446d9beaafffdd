//! Lessons: curated scenarios, one per behaviour of the paper, each a scenario link the page
//! already understands (world, seed, edits, robots, the tasks that lead to the moment) with a
//! few sentences of narrative and a [`Claim`]: the difference between courteous and myopic
//! planning the narrative promises. The page evaluates the claim on the steps it planned and
//! says whether it happened; the tests below do the same natively, through the page's own
//! model and engine, so a lesson whose difference stopped happening fails.
//!
//! Each scenario is a seed among 0–11 on which its behaviour shows with the learned estimators
//! the page uses by default, picked for a clear picture (the cart rather than the sink for
//! cooked food); how often each behaviour shows over those seeds is in `docs/web.md`, and with
//! the oracle in the behaviour tests of `tests/` (`courteous_behaviour.rs`, `home_courtesy.rs`).

use crate::model::StepEntry;
use crate::scene::Scene;
use courtesy_core::{PolicyKind, Scenario, World};

/// One lesson.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lesson {
    /// A short id, used in element ids.
    pub id: &'static str,
    /// Its title in the Lessons menu.
    pub title: &'static str,
    /// The paper's figure it shows.
    pub figure: &'static str,
    /// Two or three sentences: what to look at.
    pub narrative: &'static str,
    /// The scenario, as a URL fragment.
    pub fragment: &'static str,
    /// The difference the narrative promises.
    pub claim: Claim,
}

/// Which item a claim is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Item {
    /// The pan the cook's plan cooked in (each policy's own).
    CookedIn,
    /// An object by name.
    Named(&'static str),
}

/// The difference between courteous and myopic planning that a lesson narrates.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Claim {
    /// After step `step` the courteous plan leaves `item` where `robot` reaches it, and the
    /// myopic plan does not.
    LeftInReach {
        /// The step (from 1).
        step: usize,
        /// The item.
        item: Item,
        /// The robot who will need it.
        robot: &'static str,
    },
    /// After step `step` the courteous plan has put `item` on `fixture`, the myopic one has not.
    PutOn {
        /// The step (from 1).
        step: usize,
        /// The item.
        item: Item,
        /// The fixture.
        fixture: &'static str,
    },
    /// Courteous planning pays more than myopic for step `first`, then calls for help less
    /// often in the steps after it, and pays less over all the lesson's steps.
    PaysOffLater {
        /// The step whose extra cost pays off.
        first: usize,
    },
    /// After step `after` the scenario's free robot washes something in the courteous world
    /// (in the others it stays idle); step `later` then uses what it washed, and costs the
    /// courteous world less, with fewer help calls, than the myopic one.
    Readied {
        /// The step after which the free robot acts.
        after: usize,
        /// The step that gains from it.
        later: usize,
    },
}

/// What a lesson's claim came to on the steps planned.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// Whether the narrated difference happened.
    pub holds: bool,
    /// What happened, for people.
    pub said: String,
    /// The objects to highlight: those the courteous and myopic worlds leave in different places.
    pub focus: Vec<String>,
}

/// The lessons, in the order of the menu; the page opens on the first.
pub const LESSONS: &[Lesson] = &[
    Lesson {
        id: "cooked-food",
        title: "The cook leaves cooked food where the server reaches it",
        figure: "Fig. 5",
        narrative: "The cook is told to make oats; the server is in the restaurant too. The myopic cook \
            stops as soon as the oats are cooked, leaving the pan on the hot stove, which the server \
            cannot reach. The courteous cook, expecting the server to be asked to serve them, spends a \
            few more seconds putting the pan where the server reaches it.",
        fragment: "w=restaurant&s=1&r=cook.server&t=cook:make-oats",
        claim: Claim::LeftInReach { step: 1, item: Item::CookedIn, robot: "server" },
    },
    Lesson {
        id: "dirty-pan",
        title: "The dirty pan left for the cleaner",
        figure: "Fig. 5",
        narrative: "Now the cleaner is present instead of the server. The cleaner is short: what is on \
            the stove or a high shelf it can only wash by calling for help. The courteous cook leaves \
            the pan it cooked in where the cleaner reaches it; the myopic cook leaves it wherever its \
            own plan ends.",
        fragment: "w=restaurant&s=4&r=cook.cleaner&t=cook:make-oats",
        claim: Claim::LeftInReach { step: 1, item: Item::CookedIn, robot: "cleaner" },
    },
    Lesson {
        id: "near-the-sink",
        title: "The dirty pan near the sink",
        figure: "Fig. 1",
        narrative: "All three robots share the restaurant and the cook makes pasta. The myopic cook leaves \
            the dirty pan wherever its own plan ends; the courteous cook, weighing every robot's future, \
            puts it on the rack by the sink, which the short cleaner reaches to wash it without help.",
        fragment: "w=restaurant&s=4&r=cook.server.cleaner&t=cook:make-pasta",
        claim: Claim::PutOn { step: 1, item: Item::CookedIn, fixture: "rack" },
    },
    Lesson {
        id: "trash-to-the-bin",
        title: "The living-room robot takes the trash to the bin",
        figure: "Fig. 3",
        narrative: "In the home, the living-room robot must clear the sofa, where a wrapper lies; the \
            kitchen's bin stands by the door. The myopic robot puts the wrapper on the nearest free \
            surface. The courteous one carries it to the bin, sparing the kitchen robot a trip when it \
            is next asked to dispose of the trash.",
        fragment: "w=home&s=0&r=kitchen.living&e=mvo:wrapper:sofa;mvf:bin:5.4:3.1&t=living:clear-sofa",
        claim: Claim::PutOn { step: 1, item: Item::Named("wrapper"), fixture: "bin" },
    },
    Lesson {
        id: "pays-off-later",
        title: "Courtesy pays off two tasks later",
        figure: "Fig. 4",
        narrative: "Three tasks in a row: the cook makes oats, the server serves them, the cleaner washes \
            the pan. The courteous cook's first task costs more than the myopic cook's, because it \
            moves the pan off the stove; the server and the cleaner then call for help less often, and \
            the whole sequence costs less. Compare the totals and the help calls in red.",
        fragment: "w=restaurant&s=0&r=cook.server.cleaner&t=cook:make-oats;server:serve-food:table1;cleaner:clean-item:pan",
        claim: Claim::PaysOffLater { first: 1 },
    },
    Lesson {
        id: "proactive-cleaner",
        title: "The free cleaner readies the kitchen",
        figure: "Fig. 6",
        narrative: "Every pan waits dirty at the sink. The cleaner is given no tasks of its own (it is \
            marked free under Robots): after every second task it may spend up to 100 s readying the \
            world for the cook and the server. In the courteous world it washes a pan at the sink, so the \
            cook's next make-oats needs no one's help; a myopic or selfish robot would stay idle, and the \
            myopic cook calls the cleaner to wash a pan, at the help's cost.",
        fragment: "w=restaurant&s=1&r=cook.server.cleaner\
            &e=mvo:pan1:sink;set:pan1:dirty:1;mvo:pan2:sink;set:pan2:dirty:1;mvo:pan3:sink;set:pan3:dirty:1\
            &t=cook:make-coffee;server:serve-coffee:table1;cook:make-oats&free=cleaner",
        claim: Claim::Readied { after: 2, later: 3 },
    },
];

impl Claim {
    /// The step whose plans the claim compares (and whose differences are highlighted).
    pub fn step(&self) -> usize {
        match *self {
            Claim::LeftInReach { step, .. } | Claim::PutOn { step, .. } => step,
            Claim::PaysOffLater { first } => first,
            Claim::Readied { after, .. } => after,
        }
    }

    /// What the page highlights for the claim, for people.
    pub fn highlighted(&self) -> String {
        match *self {
            Claim::Readied { after, .. } => {
                format!("what the free robot washed after task {after} in the courteous world")
            }
            _ => format!(
                "what the courteous and myopic plans of task {} leave in different places",
                self.step()
            ),
        }
    }
}

impl Lesson {
    /// The lesson's scenario.
    pub fn scenario(&self) -> Scenario {
        Scenario::decode(self.fragment).expect("a lesson's link reads (tested)")
    }

    /// The steps the lesson narrates.
    pub fn steps(&self) -> usize {
        self.scenario().tasks.len()
    }

    /// Whether `scenario` is this lesson: its world, edits and robots (with either estimator),
    /// and at least one task, its tasks a beginning of the lesson's or the lesson's a beginning
    /// of its (stepped back, or stepped further).
    pub fn shown_by(&self, scenario: &Scenario) -> bool {
        let own = self.scenario();
        let n = own.tasks.len().min(scenario.tasks.len());
        let base = Scenario { tasks: own.tasks.clone(), estimator: own.estimator, ..scenario.clone() };
        n > 0 && scenario.tasks[..n] == own.tasks[..n] && base == own
    }

    /// What the claim came to on `steps` (planned in `world`), once the lesson's steps are there.
    pub fn outcome(&self, world: &World, steps: &[StepEntry]) -> Option<Outcome> {
        if steps.len() < self.steps() {
            return None;
        }
        let steps = &steps[..self.steps()];
        Some(match self.claim {
            Claim::LeftInReach { step, item, robot } => {
                let reach = world.robot(robot).map(|r| r.reach.clone()).unwrap_or_default();
                let [m, c] = ends(&steps[step - 1], item);
                let ok = |at: &Option<String>| at.as_ref().is_some_and(|a| reach.contains(a));
                Outcome {
                    holds: ok(&c) && !ok(&m),
                    said: format!(
                        "Courteous: {} — {} the {robot} reaches. Myopic: {} — {}.",
                        place(&c),
                        if ok(&c) { "a place" } else { "not a place" },
                        place(&m),
                        if ok(&m) { "in reach too" } else { "out of its reach" },
                    ),
                    focus: moved_apart(&steps[step - 1]),
                }
            }
            Claim::PutOn { step, item, fixture } => {
                let [m, c] = ends(&steps[step - 1], item);
                let on = |at: &Option<String>| at.as_deref() == Some(fixture);
                Outcome {
                    holds: on(&c) && !on(&m),
                    said: format!("Courteous: {}. Myopic: {}.", place(&c), place(&m)),
                    focus: moved_apart(&steps[step - 1]),
                }
            }
            Claim::PaysOffLater { first } => {
                let cost =
                    |p: PolicyKind, s: &[StepEntry]| s.iter().map(|e| e.view(p).record.cost).sum::<f64>();
                let help = |p: PolicyKind, s: &[StepEntry]| {
                    s.iter().map(|e| e.view(p).record.help_calls).sum::<usize>()
                };
                let one = &steps[first - 1..first];
                let [m1, c1] = [PolicyKind::Myopic, PolicyKind::Courteous].map(|p| cost(p, one));
                let [m, c] = [PolicyKind::Myopic, PolicyKind::Courteous].map(|p| cost(p, steps));
                let [mh, ch] = [PolicyKind::Myopic, PolicyKind::Courteous].map(|p| help(p, &steps[first..]));
                Outcome {
                    holds: c1 > m1 && ch < mh && c < m,
                    said: format!(
                        "Task {first}: courteous {c1:.1} s, myopic {m1:.1} s. The tasks after it: courteous \
                         {}, myopic {}. All {} tasks: courteous {c:.1} s, myopic {m:.1} s.",
                        help_calls(ch),
                        help_calls(mh),
                        steps.len(),
                    ),
                    focus: moved_apart(&steps[first - 1]),
                }
            }
            Claim::Readied { after, later } => {
                let step = &steps[after - 1];
                let interlude = step.view(PolicyKind::Courteous).interlude.as_ref().map(|i| &i.record);
                let idle = [PolicyKind::Myopic, PolicyKind::Selfish]
                    .iter()
                    .all(|&p| step.view(p).interlude.is_none());
                let washed: Vec<String> = interlude.map_or(Vec::new(), |i| washed(&i.plan));
                let [m, c] = [PolicyKind::Myopic, PolicyKind::Courteous]
                    .map(|p| steps[later - 1].view(p).record.clone());
                let did = match interlude {
                    None => format!("After task {after} the free robot did nothing in the courteous world."),
                    Some(i) if washed.is_empty() => {
                        format!(
                            "After task {after} the {} readied the world ({:.1} s) but washed nothing.",
                            i.robot, i.cost
                        )
                    }
                    Some(i) => {
                        format!(
                            "After task {after} the {}, free, washed {} ({:.1} s of its own).",
                            i.robot,
                            washed.join(", "),
                            i.cost
                        )
                    }
                };
                let used = washed.iter().find(|w| c.plan.iter().any(|a| names(a).contains(&w.as_str())));
                Outcome {
                    holds: used.is_some() && idle && c.cost < m.cost && c.help_calls < m.help_calls,
                    said: format!(
                        "{did} Task {later} ({}){}: courteous {:.1} s with {}; myopic {:.1} s with {}.",
                        m.task,
                        used.map_or(String::new(), |w| format!(", the courteous {} using {w}", c.robot)),
                        c.cost,
                        help_calls(c.help_calls),
                        m.cost,
                        help_calls(m.help_calls),
                    ),
                    focus: washed,
                }
            }
        })
    }
}

/// The objects a plan washes.
fn washed(plan: &[String]) -> Vec<String> {
    plan.iter()
        .filter_map(|a| {
            let words = names(a);
            (words.first() == Some(&"wash")).then(|| words.get(2).map(|w| w.to_string())).flatten()
        })
        .collect()
}

/// An action's name and arguments: `(wash cleaner pan1 sink)` → wash, cleaner, pan1, sink.
fn names(action: &str) -> Vec<&str> {
    action.trim_matches(['(', ')']).split_whitespace().collect()
}

/// The lesson `scenario` shows, if any.
pub fn lesson_of(scenario: &Scenario) -> Option<usize> {
    LESSONS.iter().position(|l| l.shown_by(scenario))
}

/// Where `item` is at the end of the myopic and of the courteous plan of `step`: a location,
/// `held by <robot>`, or nothing known.
fn ends(step: &StepEntry, item: Item) -> [Option<String>; 2] {
    [PolicyKind::Myopic, PolicyKind::Courteous].map(|p| {
        let v = step.view(p);
        let name = match item {
            Item::Named(n) => n.to_string(),
            Item::CookedIn => cooked_in(&v.record.plan)?,
        };
        whereabouts(v.trajectory.last()?, &name)
    })
}

/// The pan a plan cooked in.
fn cooked_in(plan: &[String]) -> Option<String> {
    plan.iter().find_map(|a| {
        let words = names(a);
        (words.first() == Some(&"cook")).then(|| words.get(2).map(|w| w.to_string())).flatten()
    })
}

/// Where each object is among `facts`, as the map's [`Scene`] reads them: (object, its
/// location or `held by <robot>`).
fn places(facts: &[String]) -> Vec<(String, String)> {
    let scene = Scene::of(facts);
    let on = scene
        .objects_at
        .iter()
        .flat_map(|(at, objects)| objects.iter().map(|o| (o.name.clone(), at.clone())));
    let held = scene
        .robots_at
        .values()
        .flatten()
        .flat_map(|r| r.holding.iter().map(|o| (o.clone(), format!("held by {}", r.id))));
    on.chain(held).collect()
}

/// Where `object` is among `facts`.
fn whereabouts(facts: &[String], object: &str) -> Option<String> {
    places(facts).into_iter().find(|(o, _)| o == object).map(|(_, at)| at)
}

fn help_calls(n: usize) -> String {
    match n {
        1 => "1 help call".into(),
        n => format!("{n} help calls"),
    }
}

fn place(at: &Option<String>) -> String {
    match at {
        Some(a) if a.starts_with("held by") => a.clone(),
        Some(a) => format!("on the {a}"),
        None => "nowhere known".into(),
    }
}

/// The objects the courteous and myopic plans of `step` leave in different places.
fn moved_apart(step: &StepEntry) -> Vec<String> {
    let at = |p: PolicyKind| places(step.view(p).trajectory.last().map_or(&[][..], Vec::as_slice));
    let (m, c) = (at(PolicyKind::Myopic), at(PolicyKind::Courteous));
    let differ = |a: &[(String, String)], b: &[(String, String)]| {
        a.iter().filter(|x| !b.contains(x)).map(|(o, _)| o.clone()).collect::<Vec<_>>()
    };
    let mut out = differ(&c, &m);
    out.extend(differ(&m, &c));
    out.sort();
    out.dedup();
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::tests::start;

    /// Every lesson, opened as the page opens it (the model and the engine the worker runs),
    /// shows the difference its narrative promises.
    #[test]
    fn every_lesson_shows_what_it_narrates() {
        for (i, lesson) in LESSONS.iter().enumerate() {
            let (m, _) = start(lesson.fragment);
            assert_eq!(lesson_of(&m.scenario), Some(i), "{}", lesson.id);
            assert!(m.notice.is_none(), "{}: {:?}", lesson.id, m.notice);
            let outcome = lesson.outcome(&m.world, &m.steps).expect("the lesson's steps are planned");
            assert!(outcome.holds, "{}: {}", lesson.id, outcome.said);
            assert!(!outcome.focus.is_empty(), "{}: nothing to highlight", lesson.id);
        }
    }

    #[test]
    fn a_lesson_stepped_further_or_back_is_still_the_lesson_and_another_scenario_is_not() {
        let mut s = LESSONS[4].scenario();
        assert_eq!(lesson_of(&s), Some(4));
        s.tasks.push(s.tasks[0].clone());
        assert_eq!(lesson_of(&s), Some(4), "stepped further");
        s.tasks.truncate(1);
        assert_eq!(lesson_of(&s), Some(4), "stepped back");
        s.estimator = courtesy_core::EstimatorKind::Oracle;
        assert_eq!(lesson_of(&s), Some(4), "with the other estimator");
        s.tasks.clear();
        assert_eq!(lesson_of(&s), None, "no task stepped: any scenario of that world");
        let mut s = LESSONS[4].scenario();
        s.tasks[1] = s.tasks[0].clone();
        assert_eq!(lesson_of(&s), None, "another second task");
        let mut s = LESSONS[0].scenario();
        s.seed += 1;
        assert_eq!(lesson_of(&s), None, "another seed");
    }

    #[test]
    fn the_outcome_waits_for_the_lessons_steps() {
        let lesson = &LESSONS[4];
        let (mut m, mut e) = start(lesson.fragment);
        let effects = m.update(crate::model::Msg::Undo);
        crate::model::tests::settle(&mut m, &mut e, effects);
        assert_eq!(m.steps.len(), lesson.steps() - 1);
        assert_eq!(lesson.outcome(&m.world, &m.steps), None);
    }

    #[test]
    fn the_ids_are_distinct() {
        let mut ids: Vec<&str> = LESSONS.iter().map(|l| l.id).collect();
        ids.sort();
        ids.dedup();
        assert_eq!(ids.len(), LESSONS.len());
    }
}
