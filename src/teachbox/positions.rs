//! The stored positions: numbers 1…629, optional names, the joints taught; and the document's
//! undo history (program edits and position changes).

use super::{DocState, HOME_NAME, MAX_HISTORY, MAX_NAME_CHARS, Status, Teachbox};
use crate::kinematics::Joints;
use crate::movemaster::{MAX_POSITION, MIN_POSITION, StoredPosition};
use crate::refusal::{Quantity, Refusal};
use std::sync::Arc;

/// A stored position named by the caller: a number ("12") or a name ("pick").
#[derive(Debug, Clone, PartialEq, Eq)]
pub(super) enum PositionRef {
    Number(u16),
    Name(String),
}

impl PositionRef {
    /// "12" (digits only) is a number, anything else a name (trimmed).
    pub(super) fn parse(text: &str) -> Result<Self, Refusal> {
        let text = text.trim();
        if !text.is_empty() && text.chars().all(|c| c.is_ascii_digit()) {
            let value: f64 = text.parse().unwrap_or(f64::INFINITY);
            return Ok(Self::Number(checked_number(value)?));
        }
        Ok(Self::Name(text.to_string()))
    }
}

/// A position number in 1…629.
pub(super) fn checked_number(value: f64) -> Result<u16, Refusal> {
    if value.fract() == 0.0 && (f64::from(MIN_POSITION)..=f64::from(MAX_POSITION)).contains(&value)
    {
        // In range and whole: exact as u16.
        Ok(value as u16)
    } else {
        Err(Refusal::OutOfRange {
            what: Quantity::PositionNumber,
            value,
            min: f64::from(MIN_POSITION),
            max: f64::from(MAX_POSITION),
        })
    }
}

/// A name a position can carry: 1…32 characters, not only spaces, no control characters, not a
/// bare number (that would read as a position number), not "home".
pub(super) fn checked_name(name: &str) -> Result<String, Refusal> {
    let trimmed = name.trim();
    if trimmed.is_empty()
        || trimmed.chars().count() > MAX_NAME_CHARS
        || trimmed.chars().any(char::is_control)
    {
        return Err(Refusal::InvalidName {
            name: name.to_string(),
        });
    }
    if trimmed.chars().all(|c| c.is_ascii_digit()) {
        return Err(Refusal::NameIsNumber {
            name: trimmed.to_string(),
        });
    }
    if trimmed == HOME_NAME {
        return Err(Refusal::ReservedName {
            name: HOME_NAME.into(),
        });
    }
    Ok(trimmed.to_string())
}

impl Teachbox {
    /// The stored position `number`.
    pub fn position_at(&self, number: u16) -> Option<&StoredPosition> {
        self.positions
            .binary_search_by_key(&number, |p| p.number)
            .ok()
            .map(|i| &self.positions[i])
    }

    /// A stored position by number ("12") or name; "home" is the configured home position.
    pub fn position(&self, name: &str) -> Option<Joints> {
        if name.trim() == HOME_NAME {
            return Some(self.config.home);
        }
        match PositionRef::parse(name).ok()? {
            PositionRef::Number(n) => self.position_at(n).map(|p| p.joints),
            PositionRef::Name(name) => self
                .positions
                .iter()
                .find(|p| p.name.as_deref() == Some(name.as_str()))
                .map(|p| p.joints),
        }
    }

    /// The number of a position named by number or name, if it is stored.
    pub(super) fn resolve(&self, reference: &PositionRef) -> Option<u16> {
        match reference {
            PositionRef::Number(n) => self.position_at(*n).map(|p| p.number),
            PositionRef::Name(name) => self
                .positions
                .iter()
                .find(|p| p.name.as_deref() == Some(name.as_str()))
                .map(|p| p.number),
        }
    }

    /// The lowest number not in use.
    fn free_number(&self) -> Result<u16, Refusal> {
        let mut expected = MIN_POSITION;
        for p in self.positions.iter() {
            if p.number != expected {
                break;
            }
            expected += 1;
        }
        if expected > MAX_POSITION {
            return Err(Refusal::OutOfRange {
                what: Quantity::StoredPositions,
                value: f64::from(MAX_POSITION) + 1.0,
                min: 0.0,
                max: f64::from(MAX_POSITION),
            });
        }
        Ok(expected)
    }

    /// Stores `joints` under a reference: a number (keeping its name) or a name (that position,
    /// or a new one at the lowest free number). Returns what it replaced.
    pub(super) fn put_by_ref(
        &mut self,
        reference: &PositionRef,
        joints: Joints,
    ) -> Result<Option<StoredPosition>, Refusal> {
        match reference {
            PositionRef::Number(n) => self.put_position(*n, None, false, joints),
            PositionRef::Name(name) => {
                let name = checked_name(name)?;
                let number = match self.resolve(&PositionRef::Name(name.clone())) {
                    Some(n) => n,
                    None => self.free_number()?,
                };
                self.put_position(number, Some(name), true, joints)
            }
        }
    }

    /// Stores position `number` (`name` replaces the old name when `set_name`, else the old
    /// name stays). A name used by another position is refused. Returns what it replaced.
    pub(super) fn put_position(
        &mut self,
        number: u16,
        name: Option<String>,
        set_name: bool,
        joints: Joints,
    ) -> Result<Option<StoredPosition>, Refusal> {
        let number = checked_number(f64::from(number))?;
        let name = name.map(|n| checked_name(&n)).transpose()?;
        if let Some(name) = &name
            && self
                .positions
                .iter()
                .any(|p| p.number != number && p.name.as_ref() == Some(name))
        {
            return Err(Refusal::NameTaken {
                name: name.clone(),
                number: self.resolve(&PositionRef::Name(name.clone())).unwrap_or(0),
            });
        }
        self.remember();
        match self.positions.binary_search_by_key(&number, |p| p.number) {
            Ok(i) => {
                let slot = &mut Arc::make_mut(&mut self.positions)[i];
                let previous = slot.clone();
                slot.joints = joints;
                if set_name {
                    slot.name = name;
                }
                Ok(Some(previous))
            }
            Err(i) => {
                Arc::make_mut(&mut self.positions).insert(
                    i,
                    StoredPosition {
                        number,
                        name,
                        joints,
                    },
                );
                Ok(None)
            }
        }
    }

    /// Deletes a stored position (by number or name).
    pub(super) fn delete_position(&mut self, text: &str) -> Result<StoredPosition, Refusal> {
        if text.trim() == HOME_NAME {
            return Err(Refusal::ReservedName {
                name: HOME_NAME.into(),
            });
        }
        let reference = PositionRef::parse(text)?;
        let Some(number) = self.resolve(&reference) else {
            return Err(unknown(&reference));
        };
        self.remember();
        let i = self
            .positions
            .binary_search_by_key(&number, |p| p.number)
            .map_err(|_| unknown(&reference))?;
        Ok(Arc::make_mut(&mut self.positions).remove(i))
    }

    /// Names position `number` (`None` removes its name).
    pub(super) fn rename_position(
        &mut self,
        number: u16,
        name: Option<String>,
    ) -> Result<(), Refusal> {
        let Some(joints) = self.position_at(number).map(|p| p.joints) else {
            return Err(Refusal::UndefinedPosition { number });
        };
        self.put_position(number, name, true, joints).map(|_| ())
    }

    /// The document as it is now (for undo).
    fn doc_state(&self) -> DocState {
        DocState {
            positions: self.positions.clone(),
            program: self.runner.program.clone(),
            tool_mm: self.config.robot.geometry.tool_mm,
        }
    }

    /// Keeps the document as it is before a change (a program run's own `HE`/`PD` do not count).
    pub(super) fn remember(&mut self) {
        if self.runner.is_active() {
            return;
        }
        let state = self.doc_state();
        if self.undo.last() == Some(&state) {
            return;
        }
        if self.undo.len() >= MAX_HISTORY {
            self.undo.remove(0);
        }
        self.undo.push(state);
        self.redo.clear();
    }

    fn restore(&mut self, state: DocState) {
        self.positions = state.positions;
        self.set_program_unchecked(state.program);
        self.set_tool(state.tool_mm);
    }

    /// Undoes the last document change.
    pub(super) fn undo(&mut self) -> Result<(), Refusal> {
        let state = self.undo.pop().ok_or(Refusal::NothingToUndo)?;
        self.redo.push(self.doc_state());
        self.restore(state);
        Ok(())
    }

    /// Redoes the last undone change.
    pub(super) fn redo(&mut self) -> Result<(), Refusal> {
        let state = self.redo.pop().ok_or(Refusal::NothingToRedo)?;
        self.undo.push(self.doc_state());
        self.restore(state);
        Ok(())
    }
}

fn unknown(reference: &PositionRef) -> Refusal {
    match reference {
        PositionRef::Number(number) => Refusal::UndefinedPosition { number: *number },
        PositionRef::Name(name) => Refusal::UnknownPosition { name: name.clone() },
    }
}

impl Teachbox {
    /// The status after a store: storing over a position says what it was (so nothing is lost
    /// unseen), a new one says where it went and what it holds.
    pub(super) fn stored_status(
        &self,
        reference: &PositionRef,
        previous: Option<StoredPosition>,
    ) -> Status {
        if let Some(p) = previous {
            return Status::Overwritten {
                number: p.number,
                name: p.name,
                previous_deg: p.joints.deg(),
            };
        }
        let stored = self
            .resolve(reference)
            .and_then(|number| self.positions.iter().find(|p| p.number == number));
        Status::Stored {
            number: stored.map_or(0, |p| p.number),
            name: stored.and_then(|p| p.name.clone()),
            joints_deg: self.joints.deg(),
        }
    }
}
