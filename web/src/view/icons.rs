//! Objects drawn by class — the restaurant's pan, bowl, mug and box, the home's dishware, food,
//! gadget, pillow, stationery and trash — each glyph filled by the object's state, so that a
//! dirty pan reads red, a cooked one orange and an empty box hollow before the words are read.

use yew::prelude::*;

/// The glyph's fill for an object with `flags` (the map's state words, as [`Scene::of`] gives
/// them: `dirty`, `cooked`, `empty`, or what it contains): dirty first, as it is what the
/// cleaner is for, then cooked, holding something, empty.
///
/// [`Scene::of`]: crate::scene::Scene::of
pub fn state_fill(flags: &[String]) -> &'static str {
    let has = |f: &str| flags.iter().any(|x| x == f);
    if has("dirty") {
        "#c0302b"
    } else if has("cooked") {
        "#e08a00"
    } else if flags.iter().any(|x| !["dirty", "cooked", "empty"].contains(&x.as_str())) {
        "#6f9e4f"
    } else if has("empty") {
        "#ffffff"
    } else {
        "#8a9bb0"
    }
}

/// The glyph's shapes in a unit square (y down).
fn shapes(class: &str) -> Html {
    match class {
        "pan" => html! { <>
            <circle cx="0.38" cy="0.55" r="0.33" />
            <path d="M0.7 0.5 H1.0" fill="none" stroke-width="0.14" stroke-linecap="round" />
        </> },
        "bowl" => html! { <path d="M0.03 0.42 H0.97 A0.47 0.47 0 0 1 0.03 0.42 Z" /> },
        "mug" => html! { <>
            <rect x="0.08" y="0.2" width="0.6" height="0.72" rx="0.06" />
            <path d="M0.68 0.36 C1.0 0.36 1.0 0.76 0.68 0.76" fill="none" stroke-width="0.1" />
        </> },
        "box" => html! { <>
            <rect x="0.08" y="0.22" width="0.84" height="0.72" />
            <path d="M0.08 0.42 H0.92" fill="none" />
        </> },
        "dishware" => html! { <>
            <ellipse cx="0.5" cy="0.62" rx="0.47" ry="0.24" />
            <ellipse cx="0.5" cy="0.6" rx="0.22" ry="0.1" fill="none" />
        </> },
        "food" => html! { <>
            <circle cx="0.5" cy="0.6" r="0.36" />
            <path d="M0.5 0.25 C0.55 0.1 0.72 0.06 0.8 0.1" fill="none" stroke-width="0.1" />
        </> },
        "gadget" => html! { <>
            <rect x="0.18" y="0.06" width="0.64" height="0.9" rx="0.1" />
            <rect x="0.28" y="0.18" width="0.44" height="0.56" fill="#e8eef5" />
        </> },
        "pillow" => html! { <rect x="0.04" y="0.3" width="0.92" height="0.56" rx="0.24" /> },
        "stationery" => html! { <polygon points="0.08,0.92 0.14,0.72 0.78,0.08 0.92,0.22 0.28,0.86" /> },
        "trash" => {
            html! { <polygon points="0.18,0.32 0.46,0.12 0.62,0.3 0.86,0.3 0.82,0.72 0.5,0.92 0.2,0.78 0.3,0.56" /> }
        }
        _ => html! { <circle cx="0.5" cy="0.55" r="0.38" /> },
    }
}

/// `class`'s glyph, `size` metres square with its top-left at (`x`, `y`), filled by `flags`.
pub fn object_icon(class: &str, flags: &[String], x: f64, y: f64, size: f64) -> Html {
    html! {
        <g class="icon" data-class={class.to_string()} transform={format!("translate({x:.3} {y:.3}) scale({size:.3})")}
            fill={state_fill(flags)} stroke="#333" stroke-width="0.07" aria-hidden="true">
            { shapes(class) }
        </g>
    }
}

/// The glyph alone, `px` pixels square, for the legend.
pub fn legend_icon(class: &str, flags: &[String], px: u32) -> Html {
    html! {
        <svg width={px.to_string()} height={px.to_string()} viewBox="-0.1 -0.1 1.2 1.2" aria-hidden="true">
            { object_icon(class, flags, 0.0, 0.0, 1.0) }
        </svg>
    }
}

#[cfg(test)]
mod tests {
    use super::state_fill;
    use crate::scene::Scene;

    /// The fill of `object` in the scene of `facts`, as the map draws it.
    fn fill(facts: &[&str], object: &str) -> &'static str {
        let facts: Vec<String> = facts.iter().map(|f| f.to_string()).collect();
        let scene = Scene::of(&facts);
        let o = scene.objects_at.values().flatten().find(|o| o.name == object).expect("on the map");
        state_fill(&o.flags)
    }

    #[test]
    fn dirt_shows_first_then_cooking_then_contents_then_emptiness() {
        let on = "(at x counter)";
        assert_eq!(fill(&[on, "(cooked x)", "(dirty x)"], "x"), "#c0302b");
        assert_eq!(fill(&[on, "(contains x pasta)", "(cooked x)"], "x"), "#e08a00");
        assert_eq!(fill(&[on, "(contains x oats)"], "x"), "#6f9e4f");
        assert_eq!(fill(&[on, "(empty x)"], "x"), "#ffffff");
        assert_eq!(fill(&[on], "x"), "#8a9bb0");
    }
}
