//! The serialized FMU state: an explicit, versioned, little-endian format.
//!
//! ```text
//! magic      8 bytes  the FMU's `ModelDescription::state_magic`
//! version    u32      FORMAT_VERSION
//! guid       u32 length + UTF-8 bytes
//! fmi state  u8       the state machine's state
//! payload    u32 length + bytes: the variables in table order (f64 / i32 / u8), then the
//!                     model's internal state as its `write_state` wrote it
//! checksum   u64      FNV-1a 64 over everything before it
//! ```
//! A truncated, foreign (other GUID), corrupted (checksum) or newer buffer is refused.

pub const FORMAT_VERSION: u32 = 1;

#[derive(Clone, Debug, PartialEq, Eq)]
pub enum StateError {
    Truncated { needed: usize, available: usize },
    BadMagic,
    UnsupportedVersion(u32),
    ForeignGuid(String),
    Checksum,
    InvalidValue(&'static str),
    TrailingBytes(usize),
}

impl core::fmt::Display for StateError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            StateError::Truncated { needed, available } => write!(
                f,
                "the buffer is truncated: {needed} more bytes needed, {available} available"
            ),
            StateError::BadMagic => {
                write!(f, "the buffer is not a serialized FMU state of this layer")
            }
            StateError::UnsupportedVersion(v) => write!(
                f,
                "format version {v} is not supported (this FMU reads version {FORMAT_VERSION})"
            ),
            StateError::ForeignGuid(g) => write!(f, "the state belongs to another FMU (GUID {g})"),
            StateError::Checksum => {
                write!(f, "the checksum does not match: the buffer is corrupted")
            }
            StateError::InvalidValue(what) => write!(f, "invalid value for {what}"),
            StateError::TrailingBytes(n) => write!(f, "{n} unexpected bytes after the model state"),
        }
    }
}

/// Appends little-endian values to a byte buffer.
#[derive(Default)]
pub struct StateWriter {
    bytes: Vec<u8>,
}

impl StateWriter {
    pub fn new() -> Self {
        Self::default()
    }
    pub fn f64(&mut self, value: f64) {
        self.bytes.extend_from_slice(&value.to_le_bytes());
    }
    pub fn f64s(&mut self, values: &[f64]) {
        for &v in values {
            self.f64(v);
        }
    }
    pub fn i32(&mut self, value: i32) {
        self.bytes.extend_from_slice(&value.to_le_bytes());
    }
    pub fn u32(&mut self, value: u32) {
        self.bytes.extend_from_slice(&value.to_le_bytes());
    }
    pub fn u64(&mut self, value: u64) {
        self.bytes.extend_from_slice(&value.to_le_bytes());
    }
    pub fn bool(&mut self, value: bool) {
        self.bytes.push(u8::from(value));
    }
    pub fn u8(&mut self, value: u8) {
        self.bytes.push(value);
    }
    pub fn bytes(&mut self, bytes: &[u8]) {
        self.bytes.extend_from_slice(bytes);
    }
    pub fn len(&self) -> usize {
        self.bytes.len()
    }
    pub fn is_empty(&self) -> bool {
        self.bytes.is_empty()
    }
    pub fn into_bytes(self) -> Vec<u8> {
        self.bytes
    }
    pub fn as_bytes(&self) -> &[u8] {
        &self.bytes
    }
}

/// Reads what a `StateWriter` wrote; every read checks the length first.
pub struct StateReader<'a> {
    bytes: &'a [u8],
    position: usize,
}

impl<'a> StateReader<'a> {
    pub fn new(bytes: &'a [u8]) -> Self {
        StateReader { bytes, position: 0 }
    }
    pub fn take(&mut self, n: usize) -> Result<&'a [u8], StateError> {
        let available = self.remaining();
        let truncated = StateError::Truncated {
            needed: n,
            available,
        };
        let end = self.position.checked_add(n).ok_or(truncated.clone())?;
        let slice = self.bytes.get(self.position..end).ok_or(truncated)?;
        self.position = end;
        Ok(slice)
    }
    fn array<const N: usize>(&mut self) -> Result<[u8; N], StateError> {
        let mut out = [0u8; N];
        out.copy_from_slice(self.take(N)?);
        Ok(out)
    }
    pub fn f64(&mut self) -> Result<f64, StateError> {
        Ok(f64::from_le_bytes(self.array()?))
    }
    pub fn f64s(&mut self, out: &mut [f64]) -> Result<(), StateError> {
        for v in out.iter_mut() {
            *v = self.f64()?;
        }
        Ok(())
    }
    /// An f64 that must be finite, as every value a model computes with is: `what` names it in
    /// the refusal.
    pub fn finite(&mut self, what: &'static str) -> Result<f64, StateError> {
        let x = self.f64()?;
        if x.is_finite() {
            Ok(x)
        } else {
            Err(StateError::InvalidValue(what))
        }
    }
    pub fn finite_f64s(&mut self, out: &mut [f64], what: &'static str) -> Result<(), StateError> {
        for v in out.iter_mut() {
            *v = self.finite(what)?;
        }
        Ok(())
    }
    pub fn i32(&mut self) -> Result<i32, StateError> {
        Ok(i32::from_le_bytes(self.array()?))
    }
    pub fn u32(&mut self) -> Result<u32, StateError> {
        Ok(u32::from_le_bytes(self.array()?))
    }
    pub fn u64(&mut self) -> Result<u64, StateError> {
        Ok(u64::from_le_bytes(self.array()?))
    }
    pub fn u8(&mut self) -> Result<u8, StateError> {
        let [b] = self.array::<1>()?;
        Ok(b)
    }
    pub fn bool(&mut self) -> Result<bool, StateError> {
        match self.u8()? {
            0 => Ok(false),
            1 => Ok(true),
            _ => Err(StateError::InvalidValue("a boolean")),
        }
    }
    pub fn remaining(&self) -> usize {
        self.bytes.len().saturating_sub(self.position)
    }
}

/// The envelope of a serialized state, the same for every standard's layer: the FMU's magic,
/// format version, the FMU's identity (FMI 2.0 GUID or FMI 3.0 instantiation token), the payload
/// and the checksum over all of it.
pub fn seal(magic: &[u8], identity: &str, payload: &[u8]) -> Vec<u8> {
    let mut out = StateWriter::new();
    out.bytes(magic);
    out.u32(FORMAT_VERSION);
    out.u32(identity.len() as u32);
    out.bytes(identity.as_bytes());
    out.u32(payload.len() as u32);
    out.bytes(payload);
    let checksum = crate::hash::fnv1a64(out.as_bytes());
    out.u64(checksum);
    out.into_bytes()
}

/// The payload of a sealed state of the FMU `identity`; a truncated, foreign, corrupted or
/// newer buffer is refused.
pub fn open<'a>(bytes: &'a [u8], magic: &[u8], identity: &str) -> Result<&'a [u8], StateError> {
    if bytes.len() < magic.len() + 8 {
        return Err(StateError::Truncated {
            needed: magic.len() + 8,
            available: bytes.len(),
        });
    }
    let mut r = StateReader::new(bytes);
    if r.take(magic.len())? != magic {
        return Err(StateError::BadMagic);
    }
    let version = r.u32()?;
    if version != FORMAT_VERSION {
        return Err(StateError::UnsupportedVersion(version));
    }
    let id_len = r.u32()? as usize;
    let id = r.take(id_len)?;
    if id != identity.as_bytes() {
        return Err(StateError::ForeignGuid(
            String::from_utf8_lossy(id).into_owned(),
        ));
    }
    let payload_len = r.u32()? as usize;
    let payload = r.take(payload_len)?;
    let body = bytes
        .get(..bytes.len() - r.remaining())
        .ok_or(StateError::Checksum)?;
    let checksum = r.u64()?;
    if r.remaining() != 0 {
        return Err(StateError::TrailingBytes(r.remaining()));
    }
    if crate::hash::fnv1a64(body) != checksum {
        return Err(StateError::Checksum);
    }
    Ok(payload)
}

/// Writes every variable of the table in table order (f64 / i32 / u8), then the model's
/// internal state: the model part of a payload, the same for every standard.
pub fn write_model<M: crate::Model>(model: &M, w: &mut StateWriter) {
    use crate::description::BaseType;
    use crate::model::VariableValues;
    let values = model.values();
    for v in M::DESCRIPTION.variables {
        let vr = v.value_reference;
        match v.base_type {
            BaseType::Real => w.f64(values.real(vr).unwrap_or(f64::NAN)),
            BaseType::Integer | BaseType::Enumeration(_) => w.i32(values.integer(vr).unwrap_or(0)),
            BaseType::Boolean => w.bool(values.boolean(vr).unwrap_or(false)),
        }
    }
    model.write_state(w);
}

/// Reads what `write_model` wrote into a model at its start values.
pub fn read_model<M: crate::Model>(r: &mut StateReader) -> Result<M, StateError> {
    use crate::description::BaseType;
    use crate::model::VariableValues;
    let mut model = M::new();
    {
        let values = model.values_mut();
        for v in M::DESCRIPTION.variables {
            let vr = v.value_reference;
            match v.base_type {
                BaseType::Real => {
                    let x = r.f64()?;
                    if let Some(slot) = values.real_mut(vr) {
                        *slot = x;
                    }
                }
                BaseType::Integer | BaseType::Enumeration(_) => {
                    let x = r.i32()?;
                    if let Some(slot) = values.integer_mut(vr) {
                        *slot = x;
                    }
                }
                BaseType::Boolean => {
                    let x = r.bool()?;
                    if let Some(slot) = values.boolean_mut(vr) {
                        *slot = x;
                    }
                }
            }
        }
    }
    model.read_state(r)?;
    Ok(model)
}

/// What both standards' layers keep of an instance in an FMU state: the state machine's state
/// (a byte of the layer that took it), the start time, the current time and the model.
#[derive(Clone, Debug)]
pub struct Saved<M> {
    pub machine: u8,
    pub start_time: f64,
    pub time: f64,
    pub model: M,
}

/// Serializes an instance's state in the envelope of `identity` (the GUID in FMI 2.0, the
/// instantiation token in FMI 3.0, so that neither standard's instance accepts the other's).
pub fn serialize<M: crate::Model>(identity: &str, s: &Saved<&M>) -> Vec<u8> {
    let mut payload = StateWriter::new();
    payload.u8(s.machine);
    payload.f64(s.start_time);
    payload.f64(s.time);
    write_model(s.model, &mut payload);
    seal(&M::DESCRIPTION.state_magic, identity, payload.as_bytes())
}

/// Reads what `serialize` wrote, refusing truncated, foreign, corrupted and newer buffers.
pub fn deserialize<M: crate::Model>(identity: &str, bytes: &[u8]) -> Result<Saved<M>, StateError> {
    let mut p = StateReader::new(open(bytes, &M::DESCRIPTION.state_magic, identity)?);
    let machine = p.u8()?;
    let start_time = p.f64()?;
    let time = p.f64()?;
    let model = read_model::<M>(&mut p)?;
    if p.remaining() != 0 {
        return Err(StateError::TrailingBytes(p.remaining()));
    }
    Ok(Saved {
        machine,
        start_time,
        time,
        model,
    })
}
