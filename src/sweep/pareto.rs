//! Filters and the Pareto front of a sweep's feasible designs: speed up,
//! cost per module down, frontal cross-section down.

use super::row::SweepRow;
use serde::Serialize;

/// The sweep's filters (each `None`: no limit).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct Filters {
    /// Slowest gait speed kept, m/s.
    pub min_speed_m_s: Option<f64>,
    /// Largest frontal cross-section kept, cm².
    pub max_section_cm2: Option<f64>,
    /// Highest cost per module kept, USD.
    pub max_cost_usd: Option<f64>,
}

impl Filters {
    /// Whether a feasible row is within every filter (a missing number
    /// fails a filter on it).
    pub fn keep(&self, r: &SweepRow) -> bool {
        let within = |limit: Option<f64>, v: Option<f64>, above: bool| match limit {
            None => true,
            Some(l) => v.is_some_and(|v| if above { v >= l } else { v <= l }),
        };
        r.feasible
            && within(self.min_speed_m_s, r.speed_m_s, true)
            && within(self.max_section_cm2, r.section_cm2, false)
            && within(self.max_cost_usd, r.cost_per_module_usd, false)
    }
}

/// The objectives of a row: (speed, −cost, −section), larger is better; a
/// cost that is unknown for every candidate counts the same for all.
fn objectives(r: &SweepRow) -> [f64; 3] {
    [
        r.speed_m_s.unwrap_or(f64::NEG_INFINITY),
        -r.cost_per_module_usd.unwrap_or(0.0),
        -r.section_cm2.unwrap_or(f64::INFINITY),
    ]
}

fn dominates(a: &[f64; 3], b: &[f64; 3]) -> bool {
    a.iter().zip(b).all(|(x, y)| x >= y) && a.iter().zip(b).any(|(x, y)| x > y)
}

/// Marks `passes_filters` and `pareto` on every row. O(n²) in the rows
/// that pass the filters, which is fine for the thousands a sweep holds.
pub fn mark_pareto(rows: &mut [SweepRow], filters: &Filters) {
    for r in rows.iter_mut() {
        r.passes_filters = filters.keep(r);
        r.pareto = false;
    }
    let kept: Vec<(usize, [f64; 3])> = rows
        .iter()
        .enumerate()
        .filter(|(_, r)| r.passes_filters)
        .map(|(i, r)| (i, objectives(r)))
        .collect();
    for (i, oi) in &kept {
        if !kept.iter().any(|(_, oj)| dominates(oj, oi)) {
            rows[*i].pareto = true;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::DesignPoint;

    fn row(index: usize, speed: f64, cost: Option<f64>, section: f64, feasible: bool) -> SweepRow {
        let p = DesignPoint {
            index,
            servo: "s".into(),
            battery: "b".into(),
            material: "m".into(),
            gait_angle_deg: 45.0,
            step_time_s: 1.0,
        };
        let mut r = SweepRow::failed(&p, "x: y".into());
        r.built = true;
        r.feasible = feasible;
        r.speed_m_s = Some(speed);
        r.cost_per_module_usd = cost;
        r.section_cm2 = Some(section);
        r
    }

    #[test]
    fn the_front_holds_exactly_the_undominated_feasible_designs() {
        let mut rows = vec![
            row(0, 0.02, Some(50.0), 30.0, true),  // fastest
            row(1, 0.01, Some(40.0), 30.0, true),  // cheapest
            row(2, 0.01, Some(50.0), 30.0, true),  // dominated by 0 and 1
            row(3, 0.005, Some(60.0), 20.0, true), // smallest section
            row(4, 0.05, Some(10.0), 10.0, false), // best but infeasible
            row(5, 0.02, Some(50.0), 30.0, true),  // ties 0: neither dominates
        ];
        mark_pareto(&mut rows, &Filters::default());
        let front: Vec<usize> = rows.iter().filter(|r| r.pareto).map(|r| r.index).collect();
        assert_eq!(front, vec![0, 1, 3, 5]);
        assert!(!rows[4].passes_filters);
    }

    #[test]
    fn filters_remove_designs_before_the_front_is_found() {
        let mut rows = vec![
            row(0, 0.02, Some(50.0), 30.0, true),
            row(1, 0.01, Some(40.0), 30.0, true),
            row(2, 0.015, None, 25.0, true),
        ];
        let f = Filters {
            min_speed_m_s: Some(0.012),
            max_section_cm2: Some(29.0),
            max_cost_usd: None,
        };
        mark_pareto(&mut rows, &f);
        let kept: Vec<usize> = rows
            .iter()
            .filter(|r| r.passes_filters)
            .map(|r| r.index)
            .collect();
        assert_eq!(kept, vec![2]);
        let f = Filters {
            max_cost_usd: Some(45.0),
            ..Filters::default()
        };
        mark_pareto(&mut rows, &f);
        let kept: Vec<usize> = rows
            .iter()
            .filter(|r| r.passes_filters)
            .map(|r| r.index)
            .collect();
        assert_eq!(kept, vec![1], "a missing cost fails a cost filter");
    }
}
