//! A vehicle's trail: the path flown so far, drawn at every instant of a recording from a
//! handful of entities, each point sent a few times.
//!
//! rerun draws an entity's latest value, so a path that grows must be re-sent or cut into
//! entities. Re-sending it all at each record is quadratic; cutting it into one entity per
//! finished segment (what quadlab did up to 2026-12-25) made a 20 s flight logged at 1 kHz
//! 200 entities, and a recording's cost in the SDK's file encoder and footer grows with its
//! entities (BENCHMARKS.md, "2026-12-25 afternoon").
//!
//! Here the finished segments are counted in binary: after `k` segments of
//! `segment_len` steps, *level* `j` holds `2^j` of them when bit `j` of `k` is set and
//! nothing otherwise, the higher levels the older ones. Finishing a segment is adding one:
//! the set levels below the first free one are merged with the new segment into it and
//! cleared. A flight that finishes `k` segments then draws with `⌊log₂ k⌋ + 1` level
//! entities plus the head (the points since the last finished segment, re-sent at each
//! record, so at most `segment_len + 1` points), and each point is sent at most once per
//! level. Every change is logged at the record that makes it, so at any time the levels'
//! latest values, oldest first, and the head are exactly the path flown up to then:
//! scrubbing back hides what was not yet flown.

/// One position of the trail (world frame, m, as rerun draws it).
pub(super) type Point = [f32; 3];

/// The trail of one vehicle: its levels and its head.
pub(super) struct Trail {
    segment_len: usize,
    /// Level `j`: `2^j` finished segments as one strip, or empty.
    levels: Vec<Vec<Point>>,
    /// The points since the last finished segment; starts at that segment's last point, so
    /// the drawn strips meet.
    head: Vec<Point>,
}

/// How one level changed at a record.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum LevelChange<'a> {
    /// The level now holds these points.
    Set(&'a [Point]),
    /// The level was merged into a higher one and now holds nothing.
    Cleared,
}

impl Trail {
    /// A trail cut into segments of `segment_len` steps (at least 1).
    pub fn new(segment_len: usize) -> Trail {
        let segment_len = segment_len.max(1);
        Trail {
            segment_len,
            levels: Vec::new(),
            head: Vec::with_capacity(segment_len + 1),
        }
    }

    /// Adds the vehicle's position at the next record; `changed(level, change)` hears of
    /// every level that changed with it, lower levels first.
    pub fn push(&mut self, p: Point, mut changed: impl FnMut(usize, LevelChange<'_>)) {
        self.head.push(p);
        if self.head.len() <= self.segment_len {
            return;
        }
        let mut carry = std::mem::replace(&mut self.head, Vec::with_capacity(self.segment_len + 1));
        self.head.push(p);
        for j in 0.. {
            if j == self.levels.len() {
                self.levels.push(Vec::new());
            }
            let level = &mut self.levels[j];
            if level.is_empty() {
                *level = carry;
                changed(j, LevelChange::Set(level));
                return;
            }
            // The level holds the older points; the carry starts where it ends.
            let mut older = std::mem::take(level);
            older.extend_from_slice(&carry[1..]);
            carry = older;
            changed(j, LevelChange::Cleared);
        }
    }

    /// The points since the last finished segment, ending at the latest position.
    pub fn head(&self) -> &[Point] {
        &self.head
    }

    /// Every level's points, level 0 first (empty for a level that holds nothing).
    #[cfg(test)]
    fn levels(&self) -> &[Vec<Point>] {
        &self.levels
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn point(i: usize) -> Point {
        [i as f32, 0.0, 0.0]
    }

    /// The drawn path: the levels oldest first, then the head, each strip's first point
    /// dropped where it repeats the last one drawn.
    fn drawn(trail: &Trail) -> Vec<Point> {
        let mut out: Vec<Point> = Vec::new();
        let strips = trail.levels().iter().rev().map(Vec::as_slice);
        for strip in strips.chain([trail.head()]).filter(|s| !s.is_empty()) {
            let skip = usize::from(out.last() == strip.first());
            out.extend_from_slice(&strip[skip..]);
        }
        out
    }

    #[test]
    fn the_levels_and_the_head_draw_exactly_the_path_flown_after_every_record() {
        for segment_len in [1, 2, 3, 16] {
            let mut trail = Trail::new(segment_len);
            for i in 0..500 {
                trail.push(point(i), |_, _| {});
                let want: Vec<Point> = (0..=i).map(point).collect();
                assert_eq!(drawn(&trail), want, "segment_len {segment_len}, record {i}");
                assert!(trail.head().len() <= segment_len + 1);
                assert_eq!(trail.head().last(), Some(&point(i)));
            }
        }
    }

    #[test]
    fn after_k_segments_level_j_holds_2_to_the_j_segments_when_bit_j_of_k_is_set() {
        let segment_len = 4;
        let mut trail = Trail::new(segment_len);
        for i in 0..=(37 * segment_len) {
            trail.push(point(i), |_, _| {});
        }
        let k = 37usize; // 0b100101
        assert_eq!(trail.levels().len(), 6);
        for (j, level) in trail.levels().iter().enumerate() {
            let want = if k >> j & 1 == 1 {
                (1 << j) * segment_len + 1
            } else {
                0
            };
            assert_eq!(level.len(), want, "level {j}");
        }
    }

    #[test]
    fn finishing_a_segment_clears_the_set_levels_below_the_first_free_one_and_sets_it() {
        let mut trail = Trail::new(2);
        let mut log = Vec::new();
        // Records 0..=6 finish segments at records 2, 4 and 6: counts 1, 2 (0b10), 3 (0b11).
        for i in 0..=6 {
            trail.push(point(i), |j, c| {
                log.push((
                    i,
                    j,
                    c == LevelChange::Cleared,
                    matches!(c, LevelChange::Set(_)),
                ))
            });
        }
        assert_eq!(
            log,
            [
                (2, 0, false, true),
                (4, 0, true, false),
                (4, 1, false, true),
                (6, 0, false, true),
            ]
        );
        // The merged level holds both segments as one strip, without repeating the joint.
        assert_eq!(trail.levels()[1], (0..=4).map(point).collect::<Vec<_>>());
        assert_eq!(trail.levels()[0], (4..=6).map(point).collect::<Vec<_>>());
    }

    #[test]
    fn each_point_is_sent_once_per_level_at_most() {
        let (segment_len, n) = (16, 20_001);
        let mut trail = Trail::new(segment_len);
        let mut sent = 0;
        for i in 0..n {
            trail.push(point(i), |_, c| {
                if let LevelChange::Set(points) = c {
                    sent += points.len();
                }
            });
        }
        let levels = trail.levels().len();
        assert_eq!(
            levels,
            ((n / segment_len) as f64).log2().floor() as usize + 1
        );
        assert!(
            sent <= n * levels,
            "{sent} points sent for {n} records, {levels} levels"
        );
    }
}
