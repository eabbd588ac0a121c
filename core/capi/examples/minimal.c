/* The smallest useful C firmware: an OpenCV 5-coefficient camera in f32 projects a point and
 * unprojects its pixel; the exit status is the only output. The C twin of firmware-sim's
 * `minimal` (same camera and point), for the flash figure of core/capi/README.md. */
#include "conformance_io.h"
#include "obscura.h"

int main(void) {
    const obscura_camera_f32 cam = {
        OBSCURA_MODEL_OPENCV5, 640, 480, 500.0f, 500.0f, 319.5f, 239.5f, 0.0f,
        {-0.28f, 0.07f, 5e-4f, -3e-4f, -0.01f},
    };
    /* Volatile: the compiler may not fold the inputs into the calls. */
    volatile float input[3] = {0.4f, 0.29f, 1.3f};
    const float xyz[3] = {input[0], input[1], input[2]};
    float uv[2], ray[3];
    if (obscura_project_f32(&cam, xyz, uv) != OBSCURA_OK) return 1;
    if (obscura_unproject_f32(&cam, uv, ray) != OBSCURA_OK) return 1;
    /* The ray points back at the input point: its x/z and y/z within 1e-5 of the point's. */
    float ex = ray[0] / ray[2] - xyz[0] / xyz[2], ey = ray[1] / ray[2] - xyz[1] / xyz[2];
    return (ex < 1e-5f && ex > -1e-5f && ey < 1e-5f && ey > -1e-5f) ? 0 : 1;
}
