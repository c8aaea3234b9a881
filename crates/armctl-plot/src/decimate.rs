//! Min–max thinning of long series, so figures of long simulations stay small
//! without hiding peaks.

/// Indices of the points to draw: all of them when `xs.len() <= max_points`
/// (or `max_points == 0`); otherwise the first and last point plus, for each
/// of `max_points / 2` equal-count buckets, the indices of the bucket's
/// minimum and maximum y, in index order.
pub(crate) fn keep_indices(ys: &[f64], max_points: usize) -> Vec<usize> {
    let n = ys.len();
    if max_points == 0 || n <= max_points.max(4) {
        return (0..n).collect();
    }
    let buckets = (max_points / 2).max(2);
    let mut keep = Vec::with_capacity(2 * buckets + 2);
    keep.push(0);
    for b in 0..buckets {
        let lo = b * n / buckets;
        let hi = ((b + 1) * n / buckets).max(lo + 1);
        let (mut imin, mut imax) = (lo, lo);
        for i in lo..hi {
            if ys[i] < ys[imin] {
                imin = i;
            }
            if ys[i] > ys[imax] {
                imax = i;
            }
        }
        let (a, c) = if imin <= imax { (imin, imax) } else { (imax, imin) };
        for i in [a, c] {
            if keep.last() != Some(&i) {
                keep.push(i);
            }
        }
    }
    if keep.last() != Some(&(n - 1)) {
        keep.push(n - 1);
    }
    keep
}

#[cfg(test)]
mod tests {
    use super::keep_indices;

    #[test]
    fn short_series_are_untouched() {
        let ys = [1.0, 2.0, 3.0];
        assert_eq!(keep_indices(&ys, 10), vec![0, 1, 2]);
        assert_eq!(keep_indices(&ys, 0), vec![0, 1, 2]);
    }

    #[test]
    fn long_series_keep_extrema_and_ends() {
        let n = 10_000;
        let mut ys: Vec<f64> = (0..n).map(|i| (i as f64 * 0.01).sin()).collect();
        ys[4321] = 50.0; // a spike must survive
        ys[777] = -50.0;
        let keep = keep_indices(&ys, 200);
        assert!(keep.len() <= 202, "{}", keep.len());
        assert!(keep.contains(&4321) && keep.contains(&777));
        assert_eq!(keep.first(), Some(&0));
        assert_eq!(keep.last(), Some(&(n - 1)));
        assert!(keep.windows(2).all(|w| w[0] < w[1]), "strictly increasing");
    }
}
