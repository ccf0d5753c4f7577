# The sections of a scenemark document file (.smk), format version 1. See spec/format.md.
#
# Evolution (FMT-30): fields are only ever added, with the next ordinal; none is removed,
# renumbered or retyped; a reader treats an absent field as its default. Bulk arrays are
# Data blobs of little-endian values, possibly transformed by an array codec (format.md).

@0x984a15c435f2fe3c;

using Cxx = import "/capnp/c++.capnp";
$Cxx.namespace("sm::format::schema");

# A 128-bit id (a change's UUID).
struct Uuid {
  hi @0 :UInt64;
  lo @1 :UInt64;
}

# An encoded array: `codec` names the transform applied before compression.
struct Array {
  count @0 :UInt64;     # number of elements
  codec @1 :Codec;
  bytes @2 :Data;
}

enum Codec {
  raw @0;               # little-endian elements as they are
  shuffled @1;          # bytes grouped by significance (byte k of every element, then k + 1)
  deltaShuffled @2;     # zigzag deltas of consecutive uint32 values, then shuffled
}

struct Mesh {
  positions @0 :Array;  # #V × 3 float32, x y z
  faces @1 :Array;      # #F × 3 uint32
  colors @2 :Array;     # #V × 3 uint8 or empty
  normals @3 :Array;    # #V × 3 float32 or empty
}

# The distinct segmentations the document and its history refer to, by position.
struct Segmentations {
  items @0 :List(Array);  # each: #V uint32 supervertex of each vertex
}

struct RegionRecord {
  id @0 :UInt64;
  label @1 :UInt64;     # 0: unlabelled
  note @2 :Text;
}

# The hierarchy above the mesh.
struct Hierarchy {
  segmentation @0 :Int32 = -1;        # index into Segmentations; -1: unsegmented
  regionOfSupervertex @1 :Array;      # #S uint64
  regions @2 :List(RegionRecord);     # ascending by id
}

struct Label {
  id @0 :UInt64;
  name @1 :Text;
  color @2 :UInt32;     # 0xRRGGBB
  nyu40 @3 :Int32 = -1; # -1: none
  scannet @4 :Int32 = -1;
}

struct Frame {
  id @0 :UInt64;
  fx @1 :Float64;
  fy @2 :Float64;
  cx @3 :Float64;
  cy @4 :Float64;
  width @5 :UInt32;
  height @6 :UInt32;
  cameraToWorld @7 :List(Float64);  # 16 values, row-major
  colorImage @8 :Text;
  depthImage @9 :Text;
  timestamp @10 :Float64;
}

struct MaskTile {
  union {
    uniform @0 :UInt64;     # every pixel this region id
    dense @1 :Data;         # 32 × 32 uint64, row-major
  }
}

struct Mask {
  frame @0 :UInt64;
  width @1 :UInt32;
  height @2 :UInt32;
  tiles @3 :List(MaskTile);  # row-major tile order
}

struct OptionalMask {
  present @0 :Bool;
  mask @1 :Mask;
}

struct Entry {
  key @0 :Text;
  value @1 :Text;
}

struct OptionalText {
  present @0 :Bool;
  value @1 :Text;
}

struct OptionalInt {
  present @0 :Bool;
  value @1 :Int32;
}

# Everything of a document but its mesh (which never changes).
struct State {
  hierarchy @0 :Hierarchy;
  labels @1 :List(Label);
  frames @2 :List(Frame);
  masks @3 :List(Mask);
  metadata @4 :List(Entry);
}

struct TileEdit {
  tile @0 :UInt32;
  before @1 :MaskTile;
  after @2 :MaskTile;
}

struct Op {
  union {
    replaceSegmentation :group {
      before @0 :Hierarchy;
      after @1 :Hierarchy;
    }
    assignSupervertices :group {
      supervertices @2 :Array;  # uint32
      from @3 :Array;           # uint64
      to @4 :Array;             # uint64
    }
    createRegion @5 :RegionRecord;
    deleteRegion @6 :RegionRecord;
    setRegionLabel :group {
      region @7 :UInt64;
      before @8 :UInt64;
      after @9 :UInt64;
    }
    setRegionNote :group {
      region @10 :UInt64;
      before @11 :Text;
      after @12 :Text;
    }
    createLabel @13 :Label;
    deleteLabel @14 :Label;
    renameLabel :group {
      label @15 :UInt64;
      before @16 :Text;
      after @17 :Text;
    }
    recolorLabel :group {
      label @18 :UInt64;
      before @19 :UInt32;
      after @20 :UInt32;
    }
    setLabelClasses :group {
      label @21 :UInt64;
      nyu40Before @22 :OptionalInt;
      nyu40After @23 :OptionalInt;
      scannetBefore @24 :OptionalInt;
      scannetAfter @25 :OptionalInt;
    }
    addFrame :group {
      position @26 :UInt32;
      frame @27 :Frame;
    }
    removeFrame :group {
      position @28 :UInt32;
      frame @29 :Frame;
    }
    setMask :group {
      frame @30 :UInt64;
      before @31 :OptionalMask;
      after @32 :OptionalMask;
    }
    paintMask :group {
      frame @33 :UInt64;
      edits @34 :List(TileEdit);
    }
    setMetadata :group {
      key @35 :Text;
      before @36 :OptionalText;
      after @37 :OptionalText;
    }
  }
}

struct Change {
  id @0 :Uuid;
  parent @1 :Uuid;
  author @2 :Text;
  timeMs @3 :Int64;
  title @4 :Text;
  gesture @5 :Text;
  undoes @6 :List(Uuid);
  ops @7 :List(Op);
  # A merge change (spec/merge.md MRG-30): the other side's head and its changes since the
  # common ancestor. Nil / empty for every other change.
  mergeParent @8 :Uuid;
  merged @9 :List(Change);
  # A merge change: how each of its conflicts was resolved (spec/history.md HIST-40).
  resolutions @10 :List(Resolution);
}

struct Resolution {
  conflict @0 :Text;   # the conflict's id (spec/merge.md MRG-50)
  kind @1 :Text;
  entity @2 :Text;
  choice @3 :Text;     # ours, theirs or base
  byPrefer @4 :Bool;
  author @5 :Text;
  timeMs @6 :Int64;
}

# The base state the history starts from, and every change since.
struct History {
  base @0 :State;
  changes @1 :List(Change);
}

# The current state, for opening without replay: its content hash must match.
struct Current {
  state @0 :State;
  contentHash @1 :UInt64;
  mesh @2 :MeshSummary;  # FMT-81: what the mesh section decodes to; absent in files before it
}

# A mesh known without its arrays (FMT-81): an edit that needs no geometry never decodes them.
struct MeshSummary {
  vertexCount @0 :UInt64;
  faceCount @1 :UInt64;
  hasColors @2 :Bool;
  hasNormals @3 :Bool;
  contentHash @4 :UInt64;  # of the mesh's canonical bytes (spec/model.md), as Mesh computes it
}

# One record of the journal beside a document: a committed change, with any segmentation it
# introduces (its ops refer to this record's own table).
struct JournalRecord {
  change @0 :Change;
  segmentations @1 :Segmentations;
}

# The record of a merge-in-progress document (spec/format.md FMT-100): what the finished merge
# needs besides the three documents, which the file holds whole in sections of their own.
struct MergeProgress {
  output @0 :Text;       # where the finished merge is written
  theirsName @1 :Text;   # the other document as the user named it (the merge change's title)
  prefer @2 :Text;       # "", "ours" or "theirs"
  startedBy @3 :Text;
  startedMs @4 :Int64;
  choices @5 :List(MergeChoice);
  conflicts @6 :List(MergeConflict);  # as the last run found them
  baseGiven @7 :Bool;    # the base was a document of its own (merge BASE OURS THEIRS)
}

struct MergeChoice {
  conflict @0 :Text;     # a conflict id or a unique prefix of one
  choice @1 :Text;       # ours, theirs or base
  author @2 :Text;
  timeMs @3 :Int64;
}

struct MergeConflict {
  id @0 :Text;
  kind @1 :Text;
  entity @2 :Text;
  base @3 :Text;
  ours @4 :Text;
  theirs @5 :Text;
  supervertices @6 :List(UInt32);
  choice @7 :Text;       # "" while unresolved
}
