//! Plain figures of merit for classifiers and regressors.

/// The share of `scores` on the right side of `threshold` (at or above: positive).
pub fn accuracy(scores: &[f32], labels: &[bool], threshold: f32) -> f32 {
    let right = scores
        .iter()
        .zip(labels)
        .filter(|&(&s, &l)| (s >= threshold) == l)
        .count();
    right as f32 / scores.len().max(1) as f32
}

/// Area under the ROC curve: the probability that a random positive scores above a random
/// negative (ties count half). 0.5 when either class is absent.
pub fn roc_auc(scores: &[f32], labels: &[bool]) -> f32 {
    let mut ranked: Vec<(f32, bool)> = scores.iter().copied().zip(labels.iter().copied()).collect();
    ranked.sort_by(|a, b| a.0.total_cmp(&b.0));
    let positives = labels.iter().filter(|&&l| l).count();
    let negatives = labels.len() - positives;
    if positives == 0 || negatives == 0 {
        return 0.5;
    }
    // Sum of the positives' (average) ranks, the Mann–Whitney U statistic.
    let mut rank_sum = 0.0f64;
    let mut i = 0;
    while i < ranked.len() {
        let j = i + ranked[i..]
            .iter()
            .take_while(|r| r.0 == ranked[i].0)
            .count();
        let average_rank = (i + 1 + j) as f64 / 2.0;
        rank_sum += average_rank * ranked[i..j].iter().filter(|r| r.1).count() as f64;
        i = j;
    }
    let p = positives as f64;
    ((rank_sum - p * (p + 1.0) / 2.0) / (p * negatives as f64)) as f32
}

/// Index of the largest value (the first on ties; 0 for none).
pub fn argmax(values: &[f32]) -> usize {
    values
        .iter()
        .enumerate()
        .fold((0, f32::NEG_INFINITY), |best, (i, &v)| {
            if v > best.1 { (i, v) } else { best }
        })
        .0
}

/// Euclidean distance between two 3-vectors.
pub fn distance(a: [f32; 3], b: [f32; 3]) -> f32 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f32>()
        .sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn roc_auc_of_perfect_reversed_and_tied_scores() {
        let labels = [false, false, true, true];
        assert_eq!(roc_auc(&[0.1, 0.2, 0.8, 0.9], &labels), 1.0);
        assert_eq!(roc_auc(&[0.9, 0.8, 0.2, 0.1], &labels), 0.0);
        assert_eq!(roc_auc(&[0.5; 4], &labels), 0.5);
        // One positive below one negative: 3 of 4 pairs ordered right.
        assert_eq!(roc_auc(&[0.1, 0.6, 0.5, 0.9], &labels), 0.75);
    }

    #[test]
    fn accuracy_and_argmax() {
        assert_eq!(
            accuracy(&[0.2, 0.7, 0.5], &[false, true, false], 0.5),
            2.0 / 3.0
        );
        assert_eq!(argmax(&[0.1, 0.7, 0.7, 0.2]), 1);
        assert!((distance([0.0, 3.0, 0.0], [4.0, 0.0, 0.0]) - 5.0).abs() < 1e-6);
    }
}
