//! "Did you mean" hints for mistyped field names.

/// Edit distance between two strings (by `char`): insertions, deletions,
/// substitutions and transpositions of neighbours each count one (the
/// "optimal string alignment" distance), so `gpa` is one edit from `gap`.
pub fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    let w = b.len() + 1;
    let mut d = vec![0usize; (a.len() + 1) * w];
    for i in 0..=a.len() {
        d[i * w] = i;
    }
    for (j, x) in d.iter_mut().enumerate().take(w) {
        *x = j;
    }
    for i in 1..=a.len() {
        for j in 1..=b.len() {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            let mut best = (d[(i - 1) * w + j] + 1)
                .min(d[i * w + j - 1] + 1)
                .min(d[(i - 1) * w + j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                best = best.min(d[(i - 2) * w + j - 2] + 1);
            }
            d[i * w + j] = best;
        }
    }
    d[a.len() * w + b.len()]
}

/// The candidate nearest to `word`, if it is close enough to be a likely
/// typo: at most a third of the word's length in edits (and at least one).
pub fn nearest<'a>(word: &str, candidates: &[&'a str]) -> Option<&'a str> {
    let limit = (word.chars().count() / 3).max(1);
    candidates
        .iter()
        .map(|c| (edit_distance(word, c), *c))
        .filter(|(d, _)| *d <= limit)
        .min_by_key(|(d, _)| *d)
        .map(|(_, c)| c)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distances() {
        assert_eq!(edit_distance("", "abc"), 3);
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(edit_distance("gamma_n", "gamma_n"), 0);
        assert_eq!(edit_distance("gpa", "gap"), 1);
    }

    #[test]
    fn hints_only_near_misses() {
        let names = ["diameter", "density", "speed", "lateral", "gap"];
        assert_eq!(nearest("diamter", &names), Some("diameter"));
        assert_eq!(nearest("sped", &names), Some("speed"));
        assert_eq!(nearest("viscosity", &names), None);
    }
}
