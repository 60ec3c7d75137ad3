#pragma once

namespace ssg::sim::internal {

/// Wraps MuJoCo's box-box collider (mjCOLLISIONFUNC[box][box], process-wide, once) so
/// that contacts no pair of boxes can have are dropped: MuJoCo's collider returns, for
/// boxes resting face to face, phantom contacts about a box deep (google-deepmind/mujoco
/// issue 3476, also in 2.2.2 here) that launch a resting box at metres per second. A
/// contact is kept when its depth fits within the boxes' overlap along its normal and
/// its point lies between their surfaces (docs/sim.md, "World model").
void InstallBoxBoxGuard();

/// Contacts the guard has dropped since the process started.
long BoxBoxContactsDropped();

}  // namespace ssg::sim::internal
