//! The parts of an SRDF (MoveIt's semantic robot description) that planning needs: groups
//! (`<joint>`, `<chain base_link tip_link>`, `<link>` and nested `<group>` members) and the
//! `<disable_collisions link1 link2>` pairs. Read with `roxmltree`; everything else in the file
//! (virtual joints, end effectors, group states) is ignored. Cost: O(file size), once.

use std::path::{Path, PathBuf};

use crate::{Error, Result};

/// One member of an SRDF group.
#[derive(Debug, Clone, PartialEq)]
pub enum GroupMember {
    /// A joint by name.
    Joint(String),
    /// Every joint on the path from `base` to `tip`.
    Chain {
        /// The chain's base link.
        base: String,
        /// The chain's tip link.
        tip: String,
    },
    /// A link by name (its parent joint joins the group).
    Link(String),
    /// Another group's members.
    Group(String),
}

/// What an SRDF says.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Srdf {
    /// The file read (empty for a string).
    pub source: PathBuf,
    /// Groups by name, in file order.
    pub groups: Vec<(String, Vec<GroupMember>)>,
    /// Link pairs never checked against each other.
    pub disabled: Vec<(String, String)>,
}

fn srdf_error(source: &Path, why: impl Into<String>) -> Error {
    Error::invalid("SRDF", source.display(), why)
}

impl Srdf {
    /// Reads an SRDF file.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Srdf> {
        let path = path.as_ref();
        let text =
            std::fs::read_to_string(path).map_err(|e| srdf_error(path, format!("cannot be read: {e}")))?;
        Self::from_str(&text, path)
    }

    /// Reads SRDF text; `source` names it in errors.
    #[allow(clippy::should_implement_trait)]
    pub fn from_str(text: &str, source: &Path) -> Result<Srdf> {
        let doc = roxmltree::Document::parse(text)
            .map_err(|e| srdf_error(source, format!("not well-formed XML: {e}")))?;
        let mut out = Srdf { source: source.to_path_buf(), ..Srdf::default() };
        let attr = |n: roxmltree::Node, a: &str| -> Result<String> {
            n.attribute(a).map(str::to_string).ok_or_else(|| {
                srdf_error(
                    source,
                    format!(
                        "<{}> at line {} has no '{a}' attribute",
                        n.tag_name().name(),
                        doc.text_pos_at(n.range().start).row
                    ),
                )
            })
        };
        for node in doc.root_element().children().filter(|n| n.is_element()) {
            match node.tag_name().name() {
                "group" => {
                    let name = attr(node, "name")?;
                    let mut members = Vec::new();
                    for m in node.children().filter(|n| n.is_element()) {
                        members.push(match m.tag_name().name() {
                            "joint" => GroupMember::Joint(attr(m, "name")?),
                            "link" => GroupMember::Link(attr(m, "name")?),
                            "group" => GroupMember::Group(attr(m, "name")?),
                            "chain" => {
                                GroupMember::Chain { base: attr(m, "base_link")?, tip: attr(m, "tip_link")? }
                            }
                            _ => continue,
                        });
                    }
                    out.groups.push((name, members));
                }
                "disable_collisions" => out.disabled.push((attr(node, "link1")?, attr(node, "link2")?)),
                _ => {}
            }
        }
        Ok(out)
    }

    /// The members of the group `name`, or an error listing the groups there are.
    pub fn group(&self, name: &str) -> Result<&[GroupMember]> {
        self.groups.iter().find(|(n, _)| n == name).map(|(_, m)| m.as_slice()).ok_or_else(|| {
            Error::UnknownName {
                what: format!("group in {}", self.source.display()),
                name: name.to_string(),
                expected: self.groups.iter().map(|(n, _)| n.as_str()).collect::<Vec<_>>().join(", "),
            }
        })
    }
}
