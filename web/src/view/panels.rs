//! The page's panels around the map.

use super::chart::colour;
use super::map::ROBOT_COLOURS;
use crate::app::App;
use crate::lessons::{Lesson, Outcome, LESSONS};
use crate::model::{Model, Msg, Selection, MAX_RUN};
use crate::scene::{is_help, Scene};
use courtesy_core::planning::Failure;
use courtesy_core::world::edit::{self, Edit};
use courtesy_core::WorldKind;
use courtesy_core::{EstimatorKind, PolicyKind};
use web_sys::{HtmlInputElement, HtmlSelectElement};
use yew::html::Scope;
use yew::prelude::*;

fn select_value(e: Event) -> String {
    e.target_unchecked_into::<HtmlSelectElement>().value()
}

fn input_value(e: Event) -> String {
    e.target_unchecked_into::<HtmlInputElement>().value()
}

/// Title, world kind, seed, "new layout", estimator.
pub fn header(model: &Model, link: &Scope<App>) -> Html {
    let kind = model.scenario.kind;
    let on_kind = link.callback(|e: Event| {
        Msg::SetKind(if select_value(e) == "home" { WorldKind::Home } else { WorldKind::Restaurant })
    });
    let estimators = EstimatorKind::ALL.iter().map(|&e| {
        let label = match e {
            EstimatorKind::Oracle => "oracle (exact)",
            EstimatorKind::Learned => "learned (GNN)",
        };
        html! { <option value={e.name()} selected={model.scenario.estimator == e}>{ label }</option> }
    });
    html! {
        <header>
            <h1>{ "Courtesy" }<small>{ " — courteous anticipatory planning for robots that share a space" }</small></h1>
            <div class="controls">
                <label>{ "World " }
                    <select id="kind" onchange={on_kind}>
                        <option value="restaurant" selected={kind == WorldKind::Restaurant}>{ "restaurant (cook, server, cleaner)" }</option>
                        <option value="home" selected={kind == WorldKind::Home}>{ "home (2 robots)" }</option>
                    </select>
                </label>
                <label>{ "Seed " }
                    <input id="seed" type="text" inputmode="numeric" size="8" value={model.scenario.seed.to_string()}
                        onchange={link.callback(|e: Event| Msg::SetSeed(input_value(e)))} />
                </label>
                <button id="new-layout" onclick={link.callback(|_| Msg::NewLayout)}>{ "New layout" }</button>
                <label>{ "Estimator " }
                    <select id="estimator" onchange={link.callback(|e: Event| Msg::SetEstimator(select_value(e)))}>
                        { for estimators }
                    </select>
                </label>
            </div>
        </header>
    }
}

/// The Lessons menu, and the lesson `shown` ([`Model::lesson`]): its narrative and whether what
/// it narrates happened.
pub fn lesson(model: &Model, link: &Scope<App>, shown: Option<&(usize, &Lesson, Option<Outcome>)>) -> Html {
    let current = shown.map(|(i, _, _)| *i);
    let options = LESSONS.iter().enumerate().map(|(i, l)| {
        html! { <option value={i.to_string()} selected={current == Some(i)}>{ format!("{}. {} ({})", i + 1, l.title, l.figure) }</option> }
    });
    // "Your own scenario" (disabled) only names a scenario that is no lesson.
    let on_choose = link
        .batch_callback(|e: Event| select_value(e).parse::<usize>().ok().map(|i| Msg::OpenLesson(i).into()));
    let menu = html! {
        <label>{ "Lessons " }
            <select id="lessons" onchange={on_choose} disabled={model.planning()}>
                <option value="" disabled=true selected={current.is_none()}>{ "— your own scenario —" }</option>
                { for options }
            </select>
        </label>
    };
    let Some((i, l, outcome)) = shown.map(|(i, l, o)| (*i, *l, o)) else {
        return html! { <section class="panel lesson" id="lesson" data-lesson="">{ menu }</section> };
    };
    let (holds, said) = match outcome {
        None if model.steps.len() < l.steps() && model.busy.is_none() => (
            "",
            html! {
                <p class="outcome">{ format!("The lesson's moment is step {}: ", l.steps()) }
                    <button id="replay-lesson" onclick={link.callback(move |_| Msg::OpenLesson(i))}>{ "Replay the lesson" }</button></p>
            },
        ),
        None => ("", html! { <p class="outcome">{ "Planning the lesson's steps…" }</p> }),
        Some(o) if o.holds => ("true", html! { <p class="outcome holds">{ format!("✓ {}", o.said) }</p> }),
        Some(o) => (
            "false",
            html! {
                <p class="outcome fails">{ format!("✗ Not this time: {} (with the other estimator?)", o.said) }</p>
            },
        ),
    };
    let next = (i + 1 < LESSONS.len()).then(|| html! {
        <button id="next-lesson" onclick={link.callback(move |_| Msg::OpenLesson(i + 1))}>{ "Next lesson →" }</button>
    });
    html! {
        <section class="panel lesson" id="lesson" data-lesson={l.id} data-holds={holds} aria-live="polite">
            <div class="row">{ menu }{ for next }</div>
            <h2>{ format!("Lesson {}: {} ", i + 1, l.title) }<small>{ format!("(the paper's {})", l.figure) }</small></h2>
            <p>{ l.narrative }</p>
            { said }
            <p class="hint">{ format!("Highlighted on the map and in “why this plan”: {}. Switch the map between the policies' worlds with the tabs.", l.claim.highlighted()) }</p>
        </section>
    }
}

/// Which policy's world the map shows, and the animation.
pub fn map_tabs(model: &Model, link: &Scope<App>) -> Html {
    let tabs = PolicyKind::ALL.iter().map(|&p| {
        let active = model.view_policy == p;
        html! {
            <button id={format!("view-{p}")} class={classes!("tab", active.then_some("active"))}
                style={format!("border-color: {}", colour(p))} aria-pressed={active.to_string()}
                onclick={link.callback(move |_| Msg::ViewPolicy(p))}>{ format!("{p}'s world") }</button>
        }
    });
    html! {
        <div class="tabs">
            { for tabs }
            <button id="play" disabled={model.steps.is_empty()} onclick={link.callback(|_| Msg::Play)}>{ "▶ Play last plan" }</button>
        </div>
    }
}

/// Adding fixtures and objects, and the selection's details and edits.
pub fn editor(model: &Model, link: &Scope<App>) -> Html {
    let kind = model.scenario.kind;
    let world = &model.world;
    let editable = model.can_edit();
    let disabled = editable.is_err();
    let fixture_classes = edit::addable_fixtures(kind).iter().map(|c| {
        html! { <option value={*c} selected={model.add_fixture == *c}>{ *c }</option> }
    });
    let centre = world
        .layout
        .rooms
        .first()
        .map_or((1.0, 1.0), |r| ((r.min.x + r.max.x) / 2.0, (r.min.y + r.max.y) / 2.0));
    let details = match &model.selection {
        None => {
            html! { <p class="hint">{ "Click a fixture, object or robot on the map (or focus the map and press n) to edit it." }</p> }
        }
        Some(Selection::Fixture(name)) => fixture_details(model, link, name, disabled),
        Some(Selection::Object(name)) => object_details(model, link, name, disabled),
        Some(Selection::Robot(id)) => robot_details(model, link, id, disabled),
    };
    html! {
        <div class="panel editor">
            <h2>{ "Build the kitchen" }</h2>
            if let Err(why) = &editable {
                <p class="hint locked">{ format!("Editing is off: {why}.") }</p>
            }
            <div class="row">
                <label>{ "Add a fixture " }
                    <select id="add-fixture-class" onchange={link.callback(|e: Event| Msg::SetAddFixture(select_value(e)))}>
                        { for fixture_classes }
                    </select>
                </label>
                <button id="add-fixture" disabled={disabled}
                    onclick={link.callback(move |_| Msg::AddFixtureAt(centre.0, centre.1))}>{ format!("Add in the {}", world.layout.rooms.first().map_or("room", |r| r.name.as_str())) }</button>
                <span class="hint">{ "or double-click the floor" }</span>
            </div>
            { details }
            <p class="hint keys">{ "Keys on the map: n / N next / previous · arrows move a fixture 0.1 m (Shift: 0.5 m) · Delete removes · d dirty, e empty, c cooked · Esc deselects" }</p>
        </div>
    }
}

fn fixture_details(model: &Model, link: &Scope<App>, name: &str, disabled: bool) -> Html {
    let Some(f) = model.world.layout.fixtures.iter().find(|f| f.name == name) else { return html! {} };
    let room = model.world.layout.rooms.get(f.room).map_or("?", |r| r.name.as_str());
    let object_classes = edit::addable_objects(model.scenario.kind).iter().map(|c| {
        html! { <option value={*c} selected={model.add_object == *c}>{ *c }</option> }
    });
    let fixture = f.name.clone();
    html! {
        <div class="details" id="selection">
            <p><b>{ &f.name }</b>{ format!(" — {} in the {room}, at ({:.2}, {:.2}) m, {}", f.class, f.pos.x, f.pos.y, if f.high { "high" } else { "low" }) }</p>
            <div class="row">
                <button id="remove-selected" disabled={disabled}
                    onclick={link.callback(move |_| Msg::Edit(Edit::RemoveFixture { fixture: fixture.clone() }))}>{ "Remove fixture" }</button>
                <label>{ " Put a new " }
                    <select id="add-object-class" onchange={link.callback(|e: Event| Msg::SetAddObject(select_value(e)))}>
                        { for object_classes }
                    </select>
                </label>
                <button id="add-object" disabled={disabled} onclick={link.callback(|_| Msg::AddObjectHere)}>{ "here" }</button>
            </div>
        </div>
    }
}

fn object_details(model: &Model, link: &Scope<App>, name: &str, disabled: bool) -> Html {
    let world = &model.world;
    let Some(o) = world.objects.iter().find(|o| o.name == name) else { return html! {} };
    let init: Vec<String> = world.init.iter().map(|f| f.to_string()).collect();
    let on: Vec<String> = Scene::flags(&init, name);
    let at = Scene::of(&init)
        .objects_at
        .iter()
        .find(|(_, v)| v.iter().any(|x| x.name == name))
        .map(|(k, _)| k.clone());
    let states = edit::states_of(model.scenario.kind, &o.class).into_iter().map(|state| {
        let checked = on.contains(&state);
        let (object, s) = (name.to_string(), state.clone());
        html! {
            <label class="state">
                <input type="checkbox" id={format!("state-{state}")} checked={checked} disabled={disabled}
                    onchange={link.callback(move |_| Msg::Edit(Edit::SetState { object: object.clone(), state: s.clone(), on: !checked }))} />
                { format!(" {state} ") }
            </label>
        }
    });
    let obj = name.to_string();
    let move_to = link
        .callback(move |e: Event| Msg::Edit(Edit::MoveObject { object: obj.clone(), to: select_value(e) }));
    let fixtures = world.layout.fixtures.iter().map(|f| {
        html! { <option value={f.name.clone()} selected={at.as_deref() == Some(f.name.as_str())}>{ &f.name }</option> }
    });
    let object = name.to_string();
    html! {
        <div class="details" id="selection">
            <p><b>{ &o.name }</b>{ format!(" — a {}", o.class) }</p>
            <div class="row">{ for states }</div>
            <div class="row">
                <label>{ "On " }<select id="move-object" disabled={disabled} onchange={move_to}>{ for fixtures }</select></label>
                <button id="remove-selected" disabled={disabled}
                    onclick={link.callback(move |_| Msg::Edit(Edit::RemoveObject { object: object.clone() }))}>{ "Remove object" }</button>
            </div>
        </div>
    }
}

fn robot_details(model: &Model, link: &Scope<App>, id: &str, disabled: bool) -> Html {
    let world = &model.world;
    let Ok(r) = world.robot(id) else { return html! {} };
    let init: Vec<String> = world.init.iter().map(|f| f.to_string()).collect();
    let at =
        Scene::of(&init).robots_at.iter().find(|(_, v)| v.iter().any(|x| x.id == id)).map(|(k, _)| k.clone());
    let robot = id.to_string();
    let move_to = link
        .callback(move |e: Event| Msg::Edit(Edit::MoveRobot { robot: robot.clone(), to: select_value(e) }));
    let fixtures = world.layout.fixtures.iter().map(|f| {
        html! { <option value={f.name.clone()} selected={at.as_deref() == Some(f.name.as_str())}>{ &f.name }</option> }
    });
    html! {
        <div class="details" id="selection">
            <p><b>{ &r.id }</b>{ format!(" — {}", r.description) }</p>
            <p class="reach">{ format!("Reaches (outlined on the map): {}", r.reach.join(", ")) }</p>
            <label>{ "Starts at " }<select id="move-robot" disabled={disabled} onchange={move_to}>{ for fixtures }</select></label>
        </div>
    }
}

/// Which robots are present, and each one's responsibilities with their probabilities.
pub fn robots(model: &Model, link: &Scope<App>) -> Html {
    let world = &model.world;
    // Robots change the world every task starts from: not once tasks are stepped.
    let locked = model.can_edit().is_err();
    let rows = world.robots.iter().enumerate().map(|(i, r)| {
        let present = model.scenario.robots.contains(&r.id);
        let free = model.scenario.free.as_ref() == Some(&r.id);
        let id = r.id.clone();
        let free_id = r.id.clone();
        let tasks = world.responsibilities(&r.id).map(|x| x.tasks.clone()).unwrap_or_default();
        let tasks = tasks.iter().map(|(t, p)| html! { <tr><td>{ t.to_string() }</td><td class="num">{ format!("{p:.3}") }</td></tr> });
        html! {
            <div class={classes!("robot-row", (!present).then_some("absent"))}>
                <label>
                    <input type="checkbox" id={format!("robot-{}", r.id)} checked={present} disabled={locked}
                        onchange={link.callback(move |_| Msg::ToggleRobot(id.clone()))} />
                    <b style={format!("color: {}", ROBOT_COLOURS[i % 4])}>{ format!(" {} ", r.id) }</b>
                    <span class="hint">{ &r.description }</span>
                </label>
                if present {
                    <label class="free" title="given no tasks: after every second task it spends up to 100 s readying the courteous world for the others (Sec. VI); idle in the myopic and selfish worlds">
                        <input type="checkbox" id={format!("free-{}", r.id)} checked={free} disabled={locked}
                            onchange={link.callback(move |_| Msg::ToggleFree(free_id.clone()))} />
                        { " free: no tasks, readies the courteous world" }
                    </label>
                }
                <details>
                    <summary>{ format!("responsibilities ({})", tasks.len()) }</summary>
                    <div class="scrolls"><table class="responsibilities"><tr><th>{ "task" }</th><th>{ "P" }</th></tr>{ for tasks }</table></div>
                </details>
            </div>
        }
    });
    html! {
        <div class="panel robots">
            <h2>{ "Robots" }</h2>
            { for rows }
        </div>
    }
}

/// The next task, Step / Random / Run N / Undo / Reset, progress and timing.
pub fn stepper(model: &Model, link: &Scope<App>) -> Html {
    let busy = model.busy.is_some();
    let robots = model
        .scenario
        .tasked()
        .into_iter()
        .map(|r| html! { <option value={r.clone()} selected={model.next.0 == r}>{ r.clone() }</option> });
    let tasks = model.next_tasks();
    let tasks = tasks.iter().enumerate().map(|(i, (t, p))| {
        html! { <option value={i.to_string()} selected={model.next.1 == i}>{ format!("{t}  (P {p:.2})") }</option> }
    });
    let progress = match &model.busy {
        Some(b) => html! {
            <div id="busy" class="busy"><progress max={b.of.to_string()} value={b.done.to_string()} />{ format!(" {}…", b.label) }</div>
        },
        None => html! {},
    };
    let timing = model.steps.last().map(|s| {
        let c = s.view(PolicyKind::Courteous).record.planner_ms;
        html! { <p id="step-ms" class="hint" data-ms={format!("{:.0}", s.ms)} data-courteous-ms={format!("{c:.0}")}>
            { format!("Step {} planned in {:.0} ms (courteous {:.0} ms)", s.view(PolicyKind::Myopic).record.step, s.ms, c) }</p> }
    });
    let unsolvable = (!model.unsolvable.is_empty()).then(|| {
        html! { <p id="unsolvable" class="warning">{ format!("No plan exists from the start for: {}. Those tasks will fail (400 s each).", model.unsolvable.join("; ")) }</p> }
    });
    html! {
        <div class="panel stepper">
            <h2>{ format!("Tasks — step {}", model.steps.len() + 1) }</h2>
            <div class="row">
                <select id="next-robot" aria-label="robot" onchange={link.callback(|e: Event| Msg::ChooseRobot(select_value(e)))}>{ for robots }</select>
                <select id="next-task" aria-label="task" onchange={link.callback(|e: Event| Msg::ChooseTask(select_value(e).parse().unwrap_or(0)))}>{ for tasks }</select>
            </div>
            <div class="row">
                <button id="step" disabled={busy} onclick={link.callback(|_| Msg::Step)}>{ "Step" }</button>
                <button id="step-random" disabled={busy} onclick={link.callback(|_| Msg::StepRandom)}>{ "Random step" }</button>
                <label>{ " Run " }
                    <input id="run-count" type="number" min="1" max={MAX_RUN.to_string()} value={model.run_count.to_string()} size="3"
                        onchange={link.callback(|e: Event| Msg::SetRunCount(input_value(e)))} />
                </label>
                <button id="run-n" disabled={busy} onclick={link.callback(|_| Msg::RunN)}>{ "steps" }</button>
                <button id="undo" disabled={busy || model.steps.is_empty()} onclick={link.callback(|_| Msg::Undo)}>{ "Undo" }</button>
                <button id="reset" disabled={busy} onclick={link.callback(|_| Msg::Reset)}>{ "Reset" }</button>
            </div>
            { progress }
            { for timing }
            { for unsolvable }
        </div>
    }
}

fn plan_list(plan: &[String]) -> Html {
    let items = plan.iter().map(|a| {
        let help = is_help(a);
        html! { <li class={classes!(help.then_some("help"))} title={help.then_some("a call for help: 100 s")}>{ a }</li> }
    });
    html! { <ol class="plan">{ for items }</ol> }
}

/// The three policies side by side: totals, and each step's plan (the latest open).
pub fn policies(model: &Model, link: &Scope<App>) -> Html {
    let totals = model.totals();
    let helps = model.help_calls();
    let columns = PolicyKind::ALL.iter().zip(totals.iter().zip(&helps)).map(|(&p, (total, helps))| {
        let steps = model.steps.iter().enumerate().rev().map(|(i, s)| {
            let r = &s.view(p).record;
            let last = i + 1 == model.steps.len();
            let summary = format!(
                "{}. {}: {} — {:.1} s{}{}",
                r.step,
                r.robot,
                r.task,
                r.cost,
                if r.help_calls > 0 { format!(", {} help", r.help_calls) } else { String::new() },
                match r.failure {
                    Some(Failure::Unsolvable) => " (no plan: nobody present can do it)",
                    Some(Failure::LimitReached) => " (no plan: the searches reached their limits)",
                    None if r.failed => " (no plan)",
                    None => "",
                }
            );
            let world_did = |lines: &[String], said: &'static str| {
                (!lines.is_empty()).then(|| {
                    let items = lines.iter().map(|a| html! { <li>{ a }</li> });
                    html! { <div class="afterwards"><span class="hint">{ said }</span><ul>{ for items }</ul></div> }
                })
            };
            let beforehand = world_did(&r.beforehand, "first, food not served was thrown out:");
            let afterwards = world_did(&r.afterwards, "then the diners ate:");
            let interlude = s.view(p).interlude.as_ref().map(|i| {
                let i = &i.record;
                html! {
                    <div class="interlude" data-step={i.step.to_string()} data-cost={format!("{:.1}", i.cost)}>
                        <span class="hint">{ format!("then the {}, free, readied the world ({:.1} s, not this task's cost):", i.robot, i.cost) }</span>
                        { plan_list(&i.plan) }
                    </div>
                }
            });
            html! {
                <li class={classes!("step", (r.help_calls > 0).then_some("has-help"))} data-step={r.step.to_string()}
                    data-cost={format!("{:.1}", r.cost)} data-ms={format!("{:.1}", r.planner_ms)} data-step-ms={format!("{:.1}", s.ms)}>
                    <details open={last}>
                        <summary>{ summary }</summary>
                        { for beforehand }
                        { plan_list(&r.plan) }
                        { for afterwards }
                        { for interlude }
                    </details>
                </li>
            }
        });
        html! {
            <div class="panel policy" data-policy={p.name()} style={format!("border-top-color: {}", colour(p))}>
                <h2>
                    <a href="#" onclick={link.callback(move |e: MouseEvent| { e.prevent_default(); Msg::ViewPolicy(p) })}>{ p.name() }</a>
                </h2>
                <p class="total"><span id={format!("total-{p}")} data-cost={format!("{total:.1}")}>{ format!("{total:.1} s") }</span>
                    { format!(" · {helps} help call{}", if *helps == 1 { "" } else { "s" }) }</p>
                <ol class="steps" reversed=true>{ for steps }</ol>
            </div>
        }
    });
    html! { <section class="policies">{ for columns }</section> }
}

/// "Why this plan": the courteous candidates of the last step, scored; those whose added goal
/// names an object in `focus` (a lesson's) are highlighted.
pub fn why(model: &Model, link: &Scope<App>, focus: &[String]) -> Html {
    let Some(last) = model.steps.last() else {
        return html! { <section class="panel why"><h2>{ "Why this plan" }</h2><p class="hint">{ "Step a task to see the courteous candidates." }</p></section> };
    };
    let r = &last.view(PolicyKind::Courteous).record;
    let robots: Vec<String> = r
        .candidates
        .first()
        .map(|c| c.anticipatory.iter().map(|(r, _)| r.clone()).collect())
        .unwrap_or_default();
    let head = robots.iter().map(|r| html! { <th>{ format!("V_ap {r}") }</th> });
    let rows = r.candidates.iter().enumerate().map(|(i, c)| {
        let aug = if c.augmentation.is_empty() { "(the task alone)".to_string() } else { c.augmentation.join(" ") };
        let focused = c.augmentation.iter().any(|a| a.split([' ', '(', ')']).any(|w| focus.iter().any(|f| f == w)));
        let vs = c.anticipatory.iter().map(|(_, v)| html! { <td class="num">{ format!("{v:.1}") }</td> });
        html! {
            <tr class={classes!(c.chosen.then_some("chosen"), (model.hover == Some(i)).then_some("hovered"), focused.then_some("lesson-focus"))} data-candidate={i.to_string()}
                onmouseenter={link.callback(move |_| Msg::Hover(Some(i)))} onmouseleave={link.callback(|_| Msg::Hover(None))}
                onfocus={link.callback(move |_| Msg::Hover(Some(i)))} tabindex="0">
                <td class="num">{ i + 1 }</td>
                <td class="aug">{ aug }</td>
                <td class="num">{ format!("{:.1}", c.cost) }{ if c.help_calls > 0 { html! { <span class="help">{ format!(" ({} help)", c.help_calls) }</span> } } else { html! {} } }</td>
                { for vs }
                <td class="num"><b>{ format!("{:.1}", c.total) }</b></td>
                <td>{ if c.chosen { "✓ chosen" } else { "" } }</td>
            </tr>
        }
    });
    html! {
        <section class="panel why">
            <h2>{ format!("Why this plan — courteous, step {}: {}: {}", r.step, r.robot, r.task) }</h2>
            <p class="hint">{ "Candidates from focused sampling. The chosen one minimises plan cost + Σ V_ap over the robots present. Hover a row to see the world it leaves on the map." }</p>
            <div class="scrolls">
                <table id="why">
                    <tr><th>{ "#" }</th><th>{ "goal added" }</th><th>{ "plan cost (s)" }</th>{ for head }<th>{ "total" }</th><th></th></tr>
                    { for rows }
                </table>
            </div>
        </section>
    }
}

/// The link and the downloads.
pub fn export(model: &Model, link: &Scope<App>) -> Html {
    html! {
        <section class="panel export">
            <h2>{ "Share and export" }</h2>
            <p>{ "This page's URL holds the world, its edits, the robots and the tasks stepped: send it and it replays." }</p>
            <input id="scenario-text" type="text" readonly=true aria-label="this scenario's link" value={model.scenario.encode()} size="60" />
            <div class="row">
                <button id="export-pddl" onclick={link.callback(|_| Msg::ExportPddl)}>{ "domain.pddl + problem.pddl (next task, shown world)" }</button>
                <button id="export-plans" disabled={model.steps.is_empty()} onclick={link.callback(|_| Msg::ExportPlans)}>{ "Last step's plans (IPC)" }</button>
            </div>
        </section>
    }
}
