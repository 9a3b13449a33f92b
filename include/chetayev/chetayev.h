/* chetayev: structure-preserving integration of Poincare-Chetayev equations. */
#ifndef CHETAYEV_H
#define CHETAYEV_H

#define CHETAYEV_VERSION "0.1.0"

#include "chetayev/algebra.h"
#include "chetayev/method.h"
#include "chetayev/quaternion.h"
#include "chetayev/rigid_body.h"
#include "chetayev/scene.h"
#include "chetayev/status.h"
#include "chetayev/system.h"
#include "chetayev/elliptic.h"
#include "chetayev/pieces.h"
#include "chetayev/hamel.h"
#include "chetayev/chaplygin_sleigh.h"
#include "chetayev/rolling_disk.h"
#include "chetayev/appell_hamel.h"
#include "chetayev/quasi_particle.h"
#include "chetayev/suslov.h"
#include "chetayev/model.h"
#include "chetayev/events.h"
#include "chetayev/ensemble.h"
#include "chetayev/adaptive.h"

#endif
