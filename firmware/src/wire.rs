//! The image's report lines, written without `core::fmt` (whose formatting machinery
//! would bring panic paths into the image): words separated by one space, numbers in
//! decimal, `f32` values as the 8 hexadecimal digits of their bits (exact).
//!
//! Lines (the host checker reads them):
//! - `out <loop> <period> <fault bits> <command bits>…`: one per period;
//! - `cost <item> <runs> <min> <max> <sum> <stack>`: SysTick counts of one measured item
//!   (a loop's tick or a generated function) over its runs, and its stack bytes;
//! - `calibrate <instructions> <ticks>`: a straight-line block of known length;
//! - `mark <item>`: the profile run entering an item (see `check --trace`);
//! - `done <1|0>`: the end of the run, and whether every loop and item ran.

/// Bytes the image paints below the stack pointer before each measured call: several
/// times what the deepest item uses (the batch filter step, about 4.6 kB). A `cost`
/// line's stack figure that reaches it is not a measurement, and `check` fails it.
pub const STACK_PROBE_BYTES: usize = 16 * 1024;

/// One line being built; too long a line is cut (never overflows).
pub struct Line {
    buf: [u8; 256],
    len: usize,
}

impl Default for Line {
    fn default() -> Self {
        Self::new()
    }
}

impl Line {
    /// An empty line.
    pub const fn new() -> Self {
        Self {
            buf: [0; 256],
            len: 0,
        }
    }

    fn push(&mut self, b: u8) {
        // The last byte stays free for the terminating NUL of semihosting's SYS_WRITE0.
        if self.len < 255 {
            if let Some(slot) = self.buf.get_mut(self.len) {
                *slot = b;
                self.len = self.len.wrapping_add(1);
            }
        }
    }

    /// Appends a word, preceded by a space unless the line is empty.
    pub fn word(&mut self, w: &str) -> &mut Self {
        self.space();
        for &b in w.as_bytes() {
            self.push(b);
        }
        self
    }

    fn space(&mut self) {
        if self.len > 0 {
            self.push(b' ');
        }
    }

    /// Appends a decimal number.
    pub fn dec(&mut self, mut v: u64) -> &mut Self {
        self.space();
        let mut digits = [0u8; 20];
        let mut n = 0;
        loop {
            if let Some(d) = digits.get_mut(n) {
                *d = b'0' + (v % 10) as u8;
            }
            n = n.wrapping_add(1);
            v /= 10;
            if v == 0 || n >= 20 {
                break;
            }
        }
        for i in (0..n).rev() {
            self.push(digits.get(i).copied().unwrap_or(b'?'));
        }
        self
    }

    /// Appends 8 hexadecimal digits.
    pub fn hex(&mut self, v: u32) -> &mut Self {
        self.space();
        for shift in (0..8).rev() {
            let d = ((v >> (4 * shift)) & 0xf) as u8;
            self.push(if d < 10 { b'0' + d } else { b'a' + d - 10 });
        }
        self
    }

    /// Appends an `f32` as its bits.
    pub fn f32(&mut self, v: f32) -> &mut Self {
        self.hex(v.to_bits())
    }

    /// The line with its newline and a terminating NUL, ready for SYS_WRITE0.
    pub fn terminated(&mut self) -> &[u8] {
        let end = self.len.min(254);
        if let Some(b) = self.buf.get_mut(end) {
            *b = b'\n';
        }
        if let Some(b) = self.buf.get_mut(end.wrapping_add(1)) {
            *b = 0;
        }
        self.buf.get(..end.wrapping_add(2)).unwrap_or(&[])
    }

    /// The text so far (for tests).
    pub fn as_bytes(&self) -> &[u8] {
        self.buf.get(..self.len).unwrap_or(&[])
    }
}

#[cfg(test)]
mod tests {
    use super::Line;

    #[test]
    fn formats_words_numbers_and_bits() {
        let mut l = Line::new();
        l.word("out")
            .dec(0)
            .dec(18_446_744_073_709_551_615)
            .hex(0xdead_beef);
        l.f32(1.0);
        assert_eq!(
            l.as_bytes(),
            b"out 0 18446744073709551615 deadbeef 3f800000"
        );
        assert_eq!(l.terminated().last(), Some(&0));
        let mut long = Line::new();
        for _ in 0..100 {
            long.word("abcd");
        }
        assert_eq!(long.as_bytes().len(), 255);
        assert_eq!(long.terminated().len(), 256);
    }
}
