// The figure of residual spectra (joint_map.h): amplitude against order, one line per joint (and
// labelled source), for `idcal run` and `idcal calibrate`.
#ifndef IDCAL_EXPERIMENT_SPECTRUM_FIGURE_H_
#define IDCAL_EXPERIMENT_SPECTRUM_FIGURE_H_

#include <string>
#include <utility>
#include <vector>

#include "idcal/calibration/joint_map.h"
#include "idcal/report/figure.h"

namespace idcal {

// `spectra`: (label, spectrum) pairs; a non-empty label prefixes its lines ("mcpc joint 2").
// Spectra without orders are skipped.
Figure SpectrumFigure(const std::vector<std::pair<std::string, ResidualSpectrum>>& spectra,
                      const std::string& title);

}  // namespace idcal

#endif  // IDCAL_EXPERIMENT_SPECTRUM_FIGURE_H_
