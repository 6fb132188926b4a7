//! The Illinois variant of regula falsi (Dowell & Jarratt, BIT 11 (1971) 168–174): a secant
//! step that keeps a sign change bracketed, halving the value at an end that stays put twice in
//! a row so that the bracket shrinks from both sides. Used for the contact crossings of the
//! dense output and for locating bifurcations along a continuation step.

/// A bracket [a, b] with f(a)·f(b) < 0.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Illinois {
    pub a: f64,
    pub b: f64,
    fa: f64,
    fb: f64,
    side: i8,
}

impl Illinois {
    pub fn new(a: f64, fa: f64, b: f64, fb: f64) -> Self {
        Self {
            a,
            b,
            fa,
            fb,
            side: 0,
        }
    }

    /// The secant's root: where to evaluate next.
    pub fn next(&self) -> f64 {
        (self.fa * self.b - self.fb * self.a) / (self.fa - self.fb)
    }

    /// Keeps the sign change with f(c) = `fc`.
    pub fn update(&mut self, c: f64, fc: f64) {
        if fc * self.fb > 0.0 {
            self.b = c;
            self.fb = fc;
            if self.side == -1 {
                self.fa *= 0.5;
            }
            self.side = -1;
        } else {
            self.a = c;
            self.fa = fc;
            if self.side == 1 {
                self.fb *= 0.5;
            }
            self.side = 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Illinois;

    #[test]
    fn finds_the_root_of_a_cubic_superlinearly() {
        let f = |x: f64| x * x * x - 2.0;
        let mut br = Illinois::new(0.0, f(0.0), 2.0, f(2.0));
        let mut steps = 0;
        let root = loop {
            let c = br.next();
            steps += 1;
            if (br.b - br.a).abs() < 1e-14 || f(c).abs() < 1e-15 {
                break c;
            }
            br.update(c, f(c));
        };
        assert!((root - 2f64.cbrt()).abs() < 1e-13, "{root}");
        assert!(steps < 20, "{steps}");
    }
}
