# Writes OUT, a C++ file defining shape::kBuiltinGrainModel as the text of IN (empty when IN
# does not exist yet: scripts/train_packed_model.sh makes it).
if(EXISTS "${IN}")
  file(READ "${IN}" text)
else()
  set(text "")
endif()
file(WRITE "${OUT}" "// Generated from shape/models/packed_bed_rf.txt by shape/embed_model.cmake.\nnamespace shape {\nextern const char* const kBuiltinGrainModel;\nconst char* const kBuiltinGrainModel = R\"gangue_model(${text})gangue_model\";\n}  // namespace shape\n")
