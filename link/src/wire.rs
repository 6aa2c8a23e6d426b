//! Little-endian cursor helpers that never index out of bounds.

/// A read past the end of the buffer, or bytes left after the last field:
/// the payload's length does not fit the message.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct LengthError;

/// Writes fields into a buffer; an overflow is latched and reported once.
pub(crate) struct Writer<'a> {
    buf: &'a mut [u8],
    pos: usize,
    overflow: bool,
}

impl<'a> Writer<'a> {
    pub(crate) fn new(buf: &'a mut [u8]) -> Self {
        Self {
            buf,
            pos: 0,
            overflow: false,
        }
    }

    pub(crate) fn bytes(&mut self, src: &[u8]) {
        let Some(end) = self.pos.checked_add(src.len()) else {
            self.overflow = true;
            return;
        };
        match self.buf.get_mut(self.pos..end) {
            Some(dst) => {
                // Element-wise: no length check left to panic.
                for (d, s) in dst.iter_mut().zip(src) {
                    *d = *s;
                }
                self.pos = end;
            }
            None => self.overflow = true,
        }
    }

    pub(crate) fn u8(&mut self, v: u8) {
        self.bytes(&[v]);
    }

    pub(crate) fn u16(&mut self, v: u16) {
        self.bytes(&v.to_le_bytes());
    }

    pub(crate) fn u32(&mut self, v: u32) {
        self.bytes(&v.to_le_bytes());
    }

    pub(crate) fn f32(&mut self, v: f32) {
        self.u32(v.to_bits());
    }

    /// An optional value, NaN for none.
    pub(crate) fn opt_f32(&mut self, v: Option<f32>) {
        self.f32(v.unwrap_or(f32::NAN));
    }

    /// An optional step, `u32::MAX` for none.
    pub(crate) fn opt_u32(&mut self, v: Option<u32>) {
        self.u32(v.unwrap_or(u32::MAX));
    }

    /// Bytes written, or `None` after an overflow.
    pub(crate) fn finish(self) -> Option<usize> {
        (!self.overflow).then_some(self.pos)
    }
}

/// Reads fields from a payload; running short is a length error.
pub(crate) struct Reader<'a> {
    rest: &'a [u8],
}

impl<'a> Reader<'a> {
    pub(crate) fn new(buf: &'a [u8]) -> Self {
        Self { rest: buf }
    }

    fn take<const K: usize>(&mut self) -> Result<[u8; K], LengthError> {
        let (head, tail) = self.rest.split_first_chunk::<K>().ok_or(LengthError)?;
        self.rest = tail;
        Ok(*head)
    }

    pub(crate) fn u8(&mut self) -> Result<u8, LengthError> {
        Ok(u8::from_le_bytes(self.take::<1>()?))
    }

    pub(crate) fn u16(&mut self) -> Result<u16, LengthError> {
        Ok(u16::from_le_bytes(self.take::<2>()?))
    }

    pub(crate) fn u32(&mut self) -> Result<u32, LengthError> {
        Ok(u32::from_le_bytes(self.take::<4>()?))
    }

    pub(crate) fn f32(&mut self) -> Result<f32, LengthError> {
        Ok(f32::from_bits(self.u32()?))
    }

    pub(crate) fn opt_f32(&mut self) -> Result<Option<f32>, LengthError> {
        let v = self.f32()?;
        Ok((!v.is_nan()).then_some(v))
    }

    pub(crate) fn opt_u32(&mut self) -> Result<Option<u32>, LengthError> {
        let v = self.u32()?;
        Ok((v != u32::MAX).then_some(v))
    }

    /// Succeeds only when every byte was read.
    pub(crate) fn finish(self) -> Result<(), LengthError> {
        if self.rest.is_empty() {
            Ok(())
        } else {
            Err(LengthError)
        }
    }
}
