// recorder_stage.h - the staged files and the folder of a recorder (recorder.c), for a film whose frames and
// movie join the recorder's commit (renderer.c). Not installed.
#ifndef SINEW_RECORDER_STAGE_H_
#define SINEW_RECORDER_STAGE_H_

#include "sinew/sinew.h"
#include "stage.h"

out_stage* recorder_stage(sinew_recorder* r);
// the recorder's folder, as given to sinew_recorder_open
const char* recorder_dir(const sinew_recorder* r);

#endif  // SINEW_RECORDER_STAGE_H_
