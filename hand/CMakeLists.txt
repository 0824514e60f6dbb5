# Robot hands (docs/hands.md): hands as data (model), fitted to grasps (fitting). Above the
# method's libraries and below the programs; the method itself never sees a hand.
add_subdirectory(model)
add_subdirectory(fitting)
