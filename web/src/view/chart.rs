//! The running chart of cumulative cost per policy, one line each, step by step.

use crate::model::Model;
use courtesy_core::PolicyKind;
use yew::prelude::*;

/// Each policy's colour.
pub fn colour(policy: PolicyKind) -> &'static str {
    match policy {
        PolicyKind::Myopic => "#888888",
        PolicyKind::Selfish => "#d08a00",
        PolicyKind::Courteous => "#1b6fd0",
    }
}

const W: f64 = 340.0;
const H: f64 = 170.0;
const LEFT: f64 = 44.0;
const BOTTOM: f64 = 24.0;

/// Cumulative cost after each step, per policy in the order of [`PolicyKind::ALL`] (starting
/// from 0 before the first).
pub fn series(model: &Model) -> Vec<Vec<f64>> {
    PolicyKind::ALL
        .iter()
        .map(|&p| {
            let mut sum = 0.0;
            std::iter::once(0.0)
                .chain(model.steps.iter().map(|s| {
                    sum += s.view(p).record.cost;
                    sum
                }))
                .collect()
        })
        .collect()
}

/// The chart.
pub fn cumulative_cost(model: &Model) -> Html {
    let series = series(model);
    let n = model.steps.len().max(1) as f64;
    let top = series.iter().flatten().cloned().fold(1.0, f64::max);
    let sx = |i: usize| LEFT + (W - LEFT - 8.0) * i as f64 / n;
    let sy = |v: f64| (H - BOTTOM) - (H - BOTTOM - 10.0) * v / top;
    let lines = PolicyKind::ALL.iter().zip(&series).map(|(&p, s)| {
        let points: Vec<String> =
            s.iter().enumerate().map(|(i, v)| format!("{:.1},{:.1}", sx(i), sy(*v))).collect();
        html! { <polyline points={points.join(" ")} fill="none" stroke={colour(p)} stroke-width="2.5"
        data-policy={p.name()} /> }
    });
    let legend = PolicyKind::ALL.iter().zip(&series).enumerate().map(|(row, (&p, s))| {
        let total = s.last().copied().unwrap_or(0.0);
        html! { <text x={(LEFT + 6.0).to_string()} y={(16.0 + 14.0 * row as f64).to_string()} fill={colour(p)}
        font-size="12">{ format!("{p}: {total:.1} s") }</text> }
    });
    html! {
        <div class="panel chart">
            <h2>{ "Cumulative cost" }</h2>
            <svg id="cost-chart" viewBox={format!("0 0 {W} {H}")} role="img" aria-label="cumulative cost per policy">
                <line x1={LEFT.to_string()} y1={(H - BOTTOM).to_string()} x2={(W - 4.0).to_string()} y2={(H - BOTTOM).to_string()} stroke="#999" />
                <line x1={LEFT.to_string()} y1="6" x2={LEFT.to_string()} y2={(H - BOTTOM).to_string()} stroke="#999" />
                <text x={(LEFT - 4.0).to_string()} y="14" text-anchor="end" font-size="10">{ format!("{top:.0} s") }</text>
                <text x={(LEFT - 4.0).to_string()} y={(H - BOTTOM).to_string()} text-anchor="end" font-size="10">{ "0" }</text>
                <text x={((LEFT + W) / 2.0).to_string()} y={(H - 6.0).to_string()} text-anchor="middle" font-size="10">
                    { format!("step (0–{})", model.steps.len()) }
                </text>
                { for lines }
                { for legend }
            </svg>
        </div>
    }
}
