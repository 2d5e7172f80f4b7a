//! Serialized FMU state: a versioned, self-checking byte format with no pointers in it.
//!
//! Layout: magic `IMSFMU2S` | format version (u16 LE) | GUID length (u8) | GUID | payload length (u32 LE)
//! | payload (postcard encoding of [`Core`]) | first 8 bytes of the SHA-256 of everything before.
//! A state from another FMU, another format version, or a truncated or altered array is rejected.

use sha2::{Digest, Sha256};

use crate::core::Core;
use crate::fmt::G;
use crate::machine::Phase;
use crate::model::Model;
use crate::values::check_parameter_ranges;

const MAGIC: &[u8; 8] = b"IMSFMU2S";
/// Bumped whenever the layout of any model's state changes (3: one value slot per value reference; 4: the
/// controller's state split into the shared part and the state of the law in use; 5: the flow law's integral at rest
/// and overlap estimates, the baseline's measured load; 6: model exchange's event and continuous-time modes, the
/// scenario's next time event; 7: the controller's reference estimate and the time its inputs are taken at; 8: the
/// reference estimate's count of samples since it left a level, the flow law's overlap observer; 9: that observer's
/// history as a ring; 10: the flow law's filtered rod-pressure error; 11: its filtered velocity of the stuck test;
/// 12: the commands it sent, for steadying them inside a dead band).
pub const FORMAT_VERSION: u16 = 12;
const CHECK_LEN: usize = 8;

fn checksum(bytes: &[u8]) -> [u8; CHECK_LEN] {
    let digest = Sha256::digest(bytes);
    let mut out = [0u8; CHECK_LEN];
    out.copy_from_slice(&digest[..CHECK_LEN]);
    out
}

/// Encodes `core` for the FMU with `guid`.
pub fn serialize<M: Model>(core: &Core<M>, guid: &str) -> Result<Vec<u8>, String> {
    let payload = postcard::to_allocvec(core).map_err(|e| format!("cannot encode the FMU state: {e}"))?;
    frame(guid, &payload)
}

/// Wraps an encoded payload in the header and checksum of the format.
pub fn frame(guid: &str, payload: &[u8]) -> Result<Vec<u8>, String> {
    let guid = guid.as_bytes();
    let guid_len = u8::try_from(guid.len()).map_err(|_| "GUID too long".to_string())?;
    let payload_len = u32::try_from(payload.len()).map_err(|_| "FMU state too large".to_string())?;
    let mut out = Vec::with_capacity(8 + 2 + 1 + guid.len() + 4 + payload.len() + CHECK_LEN);
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    out.push(guid_len);
    out.extend_from_slice(guid);
    out.extend_from_slice(&payload_len.to_le_bytes());
    out.extend_from_slice(payload);
    let sum = checksum(&out);
    out.extend_from_slice(&sum);
    Ok(out)
}

/// Reads bytes from `pos`, failing with a message when the array ends too early.
fn take<'a>(bytes: &'a [u8], pos: &mut usize, n: usize) -> Result<&'a [u8], String> {
    let end = pos.checked_add(n).filter(|&e| e <= bytes.len()).ok_or_else(|| {
        format!(
            "serialized FMU state is truncated ({} bytes, more expected)",
            bytes.len()
        )
    })?;
    let s = &bytes[*pos..end];
    *pos = end;
    Ok(s)
}

/// Decodes and validates a serialized state for the FMU with `guid`.
pub fn deserialize<M: Model>(bytes: &[u8], guid: &str) -> Result<Core<M>, String> {
    let mut pos = 0;
    if take(bytes, &mut pos, MAGIC.len())? != MAGIC {
        return Err("serialized FMU state does not start with this project's marker".into());
    }
    let version = u16::from_le_bytes([take(bytes, &mut pos, 1)?[0], take(bytes, &mut pos, 1)?[0]]);
    if version != FORMAT_VERSION {
        return Err(format!(
            "serialized FMU state has format version {version}, this FMU reads {FORMAT_VERSION}"
        ));
    }
    let guid_len = take(bytes, &mut pos, 1)?[0] as usize;
    let stored = take(bytes, &mut pos, guid_len)?;
    let len_bytes = take(bytes, &mut pos, 4)?;
    let payload_len = u32::from_le_bytes([len_bytes[0], len_bytes[1], len_bytes[2], len_bytes[3]]) as usize;
    let payload = take(bytes, &mut pos, payload_len)?;
    let body_end = pos;
    let sum = take(bytes, &mut pos, CHECK_LEN)?;
    if pos != bytes.len() {
        return Err(format!(
            "serialized FMU state has {} unexpected trailing bytes",
            bytes.len() - pos
        ));
    }
    if sum != checksum(&bytes[..body_end]) {
        return Err("serialized FMU state is corrupted (checksum mismatch)".into());
    }
    if stored != guid.as_bytes() {
        return Err(format!(
            "serialized FMU state belongs to another FMU (GUID {}), not {guid}",
            String::from_utf8_lossy(stored)
        ));
    }
    let (core, rest): (Core<M>, &[u8]) =
        postcard::take_from_bytes(payload).map_err(|e| format!("serialized FMU state cannot be decoded: {e}"))?;
    if !rest.is_empty() {
        return Err(format!(
            "serialized FMU state has {} unexpected trailing bytes inside its payload",
            rest.len()
        ));
    }
    validate(&core)?;
    Ok(core)
}

/// What fmi2ExitInitializationMode guarantees, checked again on a restored state: the variables match
/// the table, times are finite and ordered, parameters are finite and in range (once initialized),
/// and the model's own state is consistent with them ([`Model::validate_restored`]).
pub fn validate<M: Model>(core: &Core<M>) -> Result<(), String> {
    let bad = |what: String| Err(format!("restored FMU state refused: {what}"));
    if !core.values.matches_table(M::info().variables) {
        return bad("it does not match this FMU's variables".into());
    }
    if core.phase == Phase::Fatal {
        return bad("it was taken in the fatal state".into());
    }
    if !core.start_time.is_finite() || !core.time.is_finite() {
        return bad(format!(
            "time {} or start time {} is not finite",
            G(core.time),
            G(core.start_time)
        ));
    }
    if core.time < core.start_time {
        return bad(format!(
            "time {} lies before the start time {}",
            G(core.time),
            G(core.start_time)
        ));
    }
    if let Some(stop) = core.stop_time {
        if !stop.is_finite() || stop < core.start_time {
            return bad(format!(
                "stop time {} is not a finite time after the start time {}",
                G(stop),
                G(core.start_time)
            ));
        }
    }
    if let Some(tol) = core.tolerance {
        if !(tol > 0.0 && tol.is_finite()) {
            return bad(format!("tolerance {} is not a positive number", G(tol)));
        }
    }
    let initialized = !matches!(core.phase, Phase::Instantiated | Phase::InitializationMode);
    if initialized {
        check_parameter_ranges(M::info().variables, &core.values, |_| true)
            .and_then(|_| M::validate_tunable(&core.values))
            .or_else(bad)?;
    }
    core.model
        .validate_restored(&core.values, core.time, initialized)
        .or_else(bad)
}
